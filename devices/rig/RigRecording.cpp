#include "rig/RigRecording.h"

#include "rig/RigTrialSupervisor.h"

namespace coopdyna::rig {

namespace {

std::function<double()> orWallClock(std::function<double()> clock) {
    if (clock) return clock;
    const auto start = std::chrono::steady_clock::now();
    return [start] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
}

} // namespace

RigRecording::RigRecording(int run, const std::string& configJson, std::function<double()> clock,
                           replay::CheckpointPolicy policy)
    : clock_(orWallClock(std::move(clock))), recording_(run, true, configJson, policy, clock_) {}

std::shared_ptr<RigRecording> RigRecording::attach(RigTrialSupervisor& supervisor, int run,
                                                   const std::string& configJson,
                                                   const std::string* restored,
                                                   std::function<double()> clock,
                                                   replay::CheckpointPolicy policy) {
    auto recording = std::make_shared<RigRecording>(run, configJson, std::move(clock), policy);
    if (restored) recording->recording_.restored(supervisor.team(), *restored);
    supervisor.setObserver(recording);
    return recording;
}

RigRecording* RigRecording::of(const RigTrialSupervisor& supervisor) {
    return dynamic_cast<RigRecording*>(supervisor.observer().get());
}

// The team's checkpoint is the arena's state only when no robot drives; with `--planning auto` a
// discarded interval whose steps are not known yet would leave the shadows' streams unknown.
bool RigRecording::consistent(const RigTrialSupervisor& s) const {
    return s.betweenSteps() && !s.awaitingPlacement() && !s.discardPending();
}

void RigRecording::checkpointed(const RigTrialSupervisor& s) {
    if (s.autoPlanning()) recording_.encoder().shadowStreams(s.shadowStreams());
}

void RigRecording::afterCycle(const RigTrialSupervisor& s,
                              const std::vector<std::optional<GroundPose>>& poses) {
    afterCycle(s, [&poses] { return poses; });
}

void RigRecording::afterCycle(
    const RigTrialSupervisor& s,
    const std::function<std::vector<std::optional<GroundPose>>()>& poses) {
    const double now = clock_();
    if (now >= nextPoses_) {
        nextPoses_ = now + 0.1;
        recording_.poses(now, poses());
    }
    if (consistent(s) && recording_.betweenDecisions(s.team())) checkpointed(s);
}

std::string RigRecording::takeDue(bool force) {
    const auto now = std::chrono::steady_clock::now();
    if (!force && recording_.encoder().text().size() < 64 * 1024 &&
        now - lastTake_ < std::chrono::milliseconds(100))
        return {};
    lastTake_ = now;
    return recording_.take();
}

void RigRecording::atEnd(const RigTrialSupervisor& s) {
    if (!consistent(s)) return;
    const long before = recording_.checkpoints();
    recording_.checkpointNow(s.team());
    if (recording_.checkpoints() != before) checkpointed(s);
}

} // namespace coopdyna::rig
