// A run's recording as it runs: the encoder the team reports to, with a checkpoint block every so
// many decisions (the replay's scrub index) within a bounded share of the run's time; the text is
// taken in batches by whoever writes the file (docs/recording.md).
#pragma once

#include "experiment/GridExecutor.h"
#include "replay/DecisionLog.h"

#include <chrono>
#include <functional>
#include <string>

namespace coopdyna::replay {

struct CheckpointPolicy {
    // A checkpoint block once this many decisions have passed since the last ...
    long everyDecisions = 100;
    // ... or sooner, once the recorded planning (`--planning auto`) since the last passes this many
    // hypothetical steps (what a scrub replays stays bounded) ...
    long everyPlannedSteps = 4'000'000;
    // ... but never before the time since the last is this many times what making the last one
    // took: checkpoints take at most 1/(1+ratio) of the run's time (39: 2.5 %).
    double timeRatio = 39;
};

class RunRecording {
public:
    // The run record: run `run`, `rig` (decisions see the rig's scene), `configJson` (the run's
    // settings as one line of JSON, from which the replay rebuilds the run). The team reports to
    // observer(): executor.setObserver(&recording.observer()), detached by whoever owns both.
    RunRecording(int run, bool rig, const std::string& configJson, CheckpointPolicy policy = {},
                 std::function<double()> clock = {});

    DecisionObserver& observer() { return encoder_; }
    // The run was restored from `checkpoint` (a resume): recorded as an 'r' block.
    void restored(const GridExecutor& executor, const std::string& checkpoint);
    // Between two decisions (every robot has learned the last): a checkpoint block if one is due.
    // Returns whether it made one.
    bool betweenDecisions(const GridExecutor& executor);
    // The same, whenever nothing was recorded since the last checkpoint (a pause, a stop, the end).
    void checkpointNow(const GridExecutor& executor);
    void poses(double seconds, const std::vector<std::optional<GroundPose>>& poses) {
        encoder_.poses(seconds, poses);
    }

    // What was encoded since the last take.
    std::string take() { return encoder_.take(); }
    bool empty() { return encoder_.text().empty(); }
    DecisionLogEncoder& encoder() { return encoder_; }
    long checkpoints() const { return checkpoints_; }
    // Wall seconds spent making checkpoint texts so far.
    double checkpointSeconds() const { return checkpointSeconds_; }

private:
    DecisionLogEncoder encoder_;
    CheckpointPolicy policy_;
    long lastTick_ = -1;
    long lastPlanned_ = 0;
    long checkpoints_ = 0;
    double lastCost_ = 0;
    double checkpointSeconds_ = 0;
    std::chrono::steady_clock::time_point lastAt_;
};

} // namespace coopdyna::replay
