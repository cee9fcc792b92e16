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

// The planning thread's slice (rig/PlanningThread.h, kSliceSteps): a shadow's planning is replayed
// in the same calls.
inline constexpr long kShadowSliceSteps = 1024;

class TeamReplay {
public:
    // The run as it began (a fresh executor: the recording's decision 0). `rig`: decisions see the
    // rig's scene (robots that have finished are parked obstacles).
    TeamReplay(const Maze& maze, const ExperimentConfig& config, int run, bool rig);

    // Continues from a recorded checkpoint (CheckpointError naming `source` on a bad text).
    // `resumed`: a resume's restore point, where the rig's planning shadows began anew.
    void restore(std::string_view checkpoint, const std::string& source, bool resumed = false);
    // Replays one record; returns "" or, when what it re-derives differs from the record, the
    // first difference, naming the decision and the record's line of `source`.
    std::string step(const RecordEntry& entry, const std::string& source);

    // Verifying: a shadow's recorded stream ('h') must be the replay's own; otherwise (a seek that
    // restored a checkpoint) it is taken.
    void setVerifying(bool verifying) { verifying_ = verifying; }
    const GridExecutor& executor() const { return executor_; }
    void setRealSteps(long steps) { executor_.setRealSteps(steps); }
    // The last decision replayed (its learning may still be under way) and whether every robot
    // has learned it.
    long decision() const { return executor_.ticks(); }
    bool betweenDecisions() const { return pendingLearning_ == 0; }
    // The moves of the last decision (one per robot; a finished robot's is none).
    const std::vector<TeamMove>& moves() const { return moves_; }

private:
    // The rig's planning shadows (`--planning auto`): a copy of each learner and its own stream.
    struct Shadow {
        DynaAgent agent;
        Random rng;
    };
    void resetShadows();
    std::string shadowRecord(const RecordEntry& entry, const std::string& where);
    void planShadow(std::size_t r, long steps);

    GridExecutor executor_;
    std::vector<Shadow> shadows_;
    std::vector<long> budget_; // the running interval's budgets (0: the robot is not in it)
    std::uint64_t shadowSeed_ = 0;
    DecisionLogEncoder encoder_;
    std::vector<TeamMove> moves_;
    bool rig_;
    int pendingLearning_ = 0;
    bool verifying_ = false;
};

// The first difference between a recorded checkpoint and a replayed one: "line L column C:
// recorded '...', replayed '...'"; "" when they are equal.
std::string checkpointDifference(std::string_view recorded, std::string_view replayed);

} // namespace coopdyna::replay
