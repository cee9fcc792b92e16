// One recorded run rebuilt at any decision: the nearest recorded checkpoint at or before it,
// restored, and the recorded decisions after it re-derived (TeamReplay); and the whole run
// re-derived and checked against every record (verify).
#pragma once

#include "replay/DecisionLog.h"
#include "replay/TeamReplay.h"

#include <functional>
#include <memory>
#include <string>

namespace coopdyna::replay {

class RunReplay {
public:
    // `index` and the text it points into outlive this; `run`: which of index.runs.
    RunReplay(const RecordingIndex& index, std::size_t run, const Maze& maze,
              const ExperimentConfig& config, std::string source);

    // Decisions recorded in the run (their records in file order; a resumed run's decisions after
    // its restore point are counted again).
    long decisions() const { return static_cast<long>(runIndex().decisions.size()); }
    // The recorded decision number (tick) of the k-th decision record (1-based k).
    long tickOf(long k) const;
    // The k-th decision record (1-based) at which the team's leading trial is `trial` for the
    // `decision`-th time (1-based), or -1.
    long decisionOfTrial(int trial, long decision) const;

    // The team once decision record k (1-based; 0: the run's start) has been learned: restored from
    // the nearest checkpoint before it and replayed. Returns "" or what went wrong (a record the
    // replay does not reproduce, naming the decision and line).
    std::string seek(long k);
    const GridExecutor& executor() const { return replay_->executor(); }
    // The moves of decision k after seek(k) (what the robots did in it).
    const std::vector<TeamMove>& moves() const { return replay_->moves(); }
    long position() const { return decision_; }
    // Checkpoint records restored by the last seek (0: it replayed from the start) and the decision
    // records it replayed.
    long lastSeekReplayed() const { return lastReplayed_; }
    bool lastSeekRestored() const { return lastRestored_; }

    // Re-derives the whole run from its start, checking every record (each checkpoint byte for
    // byte). Returns "" or the first difference. `checkpoints` gets how many were checked.
    std::string verify(long* checkpointsChecked = nullptr, long* decisionsChecked = nullptr);

private:
    const RunIndex& runIndex() const { return index_.runs[run_]; }
    // Replays entries [from, to) from the current state; with `checkpoints` (verify) each recorded
    // checkpoint is compared too, and counted there.
    std::string replayEntries(std::size_t from, std::size_t to, long* checkpoints);
    void fresh();

    const RecordingIndex& index_;
    std::size_t run_;
    Maze maze_;
    ExperimentConfig config_;
    std::string source_;
    std::unique_ptr<TeamReplay> replay_;
    std::size_t next_ = 0; // the next entry the current state would replay
    long decision_ = 0;
    long lastReplayed_ = 0;
    bool lastRestored_ = false;
};

} // namespace coopdyna::replay
