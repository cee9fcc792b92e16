// The recording's text (docs/recording.md): the encoder that turns a team's decisions, learning and
// planning into lines, and the index that finds runs, decisions and checkpoints in a recording.
#pragma once

#include "experiment/GridExecutor.h"
#include "geometry/GroundPose.h"

#include <cstddef>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace coopdyna::replay {

// The first line of every recording.log.
inline constexpr std::string_view kRecordingMagic = "coopdyna-recording 1";

// A recording that cannot be read: the message starts with "SOURCE:LINE:COLUMN: ".
class RecordingError : public std::runtime_error {
public:
    RecordingError(const std::string& source, long line, int column, const std::string& what);
    long line() const { return line_; }

private:
    long line_;
};

// Encodes what a team does as the recording's lines, into text() (the caller takes and writes it).
// The same encoder re-encodes what a replay does, so a verified replay reproduces the lines byte
// for byte (the decisions' time aside, which replay takes from the recording: setTime()).
class DecisionLogEncoder final : public DecisionObserver {
public:
    // `clock`: the seconds a decision is stamped with (default: since the encoder was made).
    explicit DecisionLogEncoder(std::function<double()> clock = {});

    void decided(const GridExecutor& executor, const std::vector<TeamMove>& moves) override;
    void learned(const GridExecutor& executor, int r, const TeamMove& move,
                 const RealStepReport& report, const std::vector<Delivery>& delivered) override;
    void planned(const GridExecutor& executor, int r, long minSteps, long maxSteps,
                 long steps) override;
    void mazeChanged(const GridExecutor& executor) override;
    void shadowsStarted(const std::vector<long>& budget) override;
    void shadowsSwapped(const std::vector<long>& planned) override;
    void shadowsDiscarded() override;
    void discardedPlanned(const std::vector<long>& planned) override;
    // The planning shadows' random streams (`--planning auto`), after a checkpoint block: one 'h'
    // line per robot.
    void shadowStreams(const std::vector<std::string>& states);

    // "coopdyna-recording 1" (a new file), "run N grid|rig".
    void header();
    void runBegins(int run, bool rig);
    // A checkpoint block of decision `tick`: 'c' (the state here) or 'r' (a resume restored it).
    void checkpoint(char kind, long tick, std::string_view text);
    // The robots' tracked poses at `seconds` (rig time); nullopt: not seen; "=" where a robot's is
    // the same as in the last pose record (at the recorded precision: mm, centiradians).
    void poses(double seconds, const std::vector<std::optional<GroundPose>>& poses);
    // The seconds the next decision is stamped with, instead of the clock's (replay).
    void setTime(double seconds) { fixedTime_ = seconds; }

    // The text so far (planning runs still held are written first).
    std::string& text() {
        flushPlanning();
        return out_;
    }
    std::string take();
    long decisions() const { return decisions_; }
    long plannedSteps() const { return planned_; } // hypothetical steps recorded with `p` lines

private:
    // Planning calls are held per robot and written as runs ("p R MIN MAX STEPS xCOUNT") before
    // the next record of another kind: each robot plans on its own learner and stream, so the
    // order among robots does not matter, and the rig's after-learning planning is thousands of
    // calls of 64 steps per decision.
    struct PlanningRun {
        long minSteps, maxSteps, steps, count;
    };
    void flushPlanning();
    std::vector<std::vector<PlanningRun>> planning_;
    bool planningHeld_ = false;

    std::function<double()> clock_;
    std::optional<double> fixedTime_;
    std::string out_;
    int leadingTrial_ = 0;
    std::vector<std::string> lastPoses_; // each robot's in the last pose record ("": none)
    long decisions_ = 0;
    long planned_ = 0;
};

// One record of a recording: a line, or a checkpoint block (its header line and its text).
struct RecordEntry {
    char kind = 0;         // 'd' decision, 'l' learned, 'p' planned, 't' trial, 'c'/'r' checkpoint,
                           // 'm' the maze changed (its text in the block),
                           // 'q' poses, 'R' run line; the rig's planning shadows: 'i' started,
                           // 's' swapped in, 'z' discarded, 'x' a discarded one's steps, 'h' a
                           // shadow's random stream
    long line = 0;         // 1-based line of the record's (header) line
    std::string_view text; // the line without '\n'
    std::string_view block; // 'c'/'r': the checkpoint's text
    long tick = 0;          // 'd', 'c', 'r': the decision; 't': the trial; 'R': the run
};

struct RunIndex {
    int run = 0;
    bool rig = false;
    std::string_view config; // the run line's settings (one line of JSON)
    std::size_t first = 0;   // entries [first, end)
    std::size_t end = 0;
    std::vector<std::size_t> decisions;   // entry indices of the 'd' records, in file order
    std::vector<std::size_t> checkpoints; // ... of 'c' and 'r' records
};

struct RecordingIndex {
    std::vector<RecordEntry> entries;
    std::vector<RunIndex> runs;
    std::size_t wholeBytes = 0; // bytes of complete records; the rest is a torn tail
    long decisionCount() const;
};

// Splits `text` into records. A torn tail (a last line without its '\n', a block shorter than its
// header says) is left out (wholeBytes says where it begins); anything else malformed throws
// RecordingError naming `source`, the line and the column.
RecordingIndex indexRecording(std::string_view text, const std::string& source);

// The size in bytes of the complete records at the start of `text` (what an appending writer
// keeps); throws RecordingError as indexRecording() on a malformed record.
std::size_t wholeRecordBytes(std::string_view text);

} // namespace coopdyna::replay
