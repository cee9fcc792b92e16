// A rig run's recording (docs/recording.md): the team's decisions, learning and planning (the
// planning shadows of `--planning auto` included), the tracked poses ten times a second and a
// checkpoint block whenever one is due and no robot drives. Lives with the supervisor and is used
// on its thread only; whoever writes recording.log takes its text.
#pragma once

#include "replay/RunRecording.h"

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace coopdyna::rig {

class RigTrialSupervisor;

class RigRecording final : public DecisionObserver {
public:
    // Made and handed to `supervisor` (which keeps it); `restored`: the checkpoint the supervisor
    // was restored from (a resume). `clock`: the seconds decisions and poses are stamped with.
    static std::shared_ptr<RigRecording> attach(RigTrialSupervisor& supervisor, int run,
                                                const std::string& configJson,
                                                const std::string* restored,
                                                std::function<double()> clock = {},
                                                replay::CheckpointPolicy policy = {});
    // The recording `supervisor` reports to, or nullptr.
    static RigRecording* of(const RigTrialSupervisor& supervisor);

    // After a control cycle, on the rig's thread: the poses (at most ten a second of the clock) and
    // a checkpoint block when one is due and the team is between steps.
    void afterCycle(const RigTrialSupervisor& supervisor,
                    const std::vector<std::optional<GroundPose>>& poses);
    // The same with the poses read only when they are due.
    void afterCycle(const RigTrialSupervisor& supervisor,
                    const std::function<std::vector<std::optional<GroundPose>>()>& poses);
    // The trial ends (finished, stopped): a checkpoint block of where it stands, if no robot
    // drives.
    void atEnd(const RigTrialSupervisor& supervisor);
    std::string take() { return recording_.take(); }
    // What was recorded, once at least 0.1 s (wall) have passed since the last take or it has
    // grown past 64 KiB, or at once with `force`; "" otherwise (batches for the recorder).
    std::string takeDue(bool force = false);
    bool empty() { return recording_.empty(); }
    replay::RunRecording& recording() { return recording_; }

    void decided(const GridExecutor& e, const std::vector<TeamMove>& moves) override {
        recording_.observer().decided(e, moves);
    }
    void learned(const GridExecutor& e, int r, const TeamMove& move, const RealStepReport& report,
                 const std::vector<Delivery>& delivered) override {
        recording_.observer().learned(e, r, move, report, delivered);
    }
    void planned(const GridExecutor& e, int r, long minSteps, long maxSteps, long steps) override {
        recording_.observer().planned(e, r, minSteps, maxSteps, steps);
    }
    void shadowsStarted(const std::vector<long>& budget) override {
        recording_.observer().shadowsStarted(budget);
    }
    void shadowsSwapped(const std::vector<long>& planned) override {
        recording_.observer().shadowsSwapped(planned);
    }
    void shadowsDiscarded() override { recording_.observer().shadowsDiscarded(); }
    void discardedPlanned(const std::vector<long>& planned) override {
        recording_.observer().discardedPlanned(planned);
    }

    RigRecording(int run, const std::string& configJson, std::function<double()> clock,
                 replay::CheckpointPolicy policy);

private:
    bool consistent(const RigTrialSupervisor& supervisor) const;
    void checkpointed(const RigTrialSupervisor& supervisor);

    std::function<double()> clock_;
    replay::RunRecording recording_;
    double nextPoses_ = 0;
    std::chrono::steady_clock::time_point lastTake_ = std::chrono::steady_clock::now();
};

} // namespace coopdyna::rig
