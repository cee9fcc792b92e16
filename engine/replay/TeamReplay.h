// A team rebuilt from a recording: the grid executor of the recorded run, restored from a recorded
// checkpoint and stepped through the recorded decisions, each re-derived and checked against what
// was recorded (docs/recording.md, "Replay").
#pragma once

#include "experiment/GridExecutor.h"
#include "replay/DecisionLog.h"

#include <string>
#include <string_view>
#include <vector>

namespace coopdyna::replay {

class TeamReplay {
public:
    // The run as it began (a fresh executor: the recording's decision 0). `rig`: decisions see the
    // rig's scene (robots that have finished are parked obstacles).
    TeamReplay(const Maze& maze, const ExperimentConfig& config, int run, bool rig);

    // Continues from a recorded checkpoint (CheckpointError naming `source` on a bad text).
    void restore(std::string_view checkpoint, const std::string& source);
    // Replays one record; returns "" or, when what it re-derives differs from the record, the
    // first difference, naming the decision and the record's line of `source`.
    std::string step(const RecordEntry& entry, const std::string& source);

    const GridExecutor& executor() const { return executor_; }
    // The last decision replayed (its learning may still be under way) and whether every robot
    // has learned it.
    long decision() const { return executor_.ticks(); }
    bool betweenDecisions() const { return pendingLearning_ == 0; }
    // The moves of the last decision (one per robot; a finished robot's is none).
    const std::vector<TeamMove>& moves() const { return moves_; }

private:
    GridExecutor executor_;
    DecisionLogEncoder encoder_;
    std::vector<TeamMove> moves_;
    bool rig_;
    int pendingLearning_ = 0;
};

// The first difference between a recorded checkpoint and a replayed one: "line L column C:
// recorded '...', replayed '...'"; "" when they are equal.
std::string checkpointDifference(std::string_view recorded, std::string_view replayed);

} // namespace coopdyna::replay
