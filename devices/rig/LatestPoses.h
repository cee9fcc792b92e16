// A thread-safe pose source: the tracker publishes, the supervisor reads; stale poses count as
// lost.
#pragma once

#include "rig/PoseSource.h"

#include <chrono>
#include <mutex>

namespace coopdyna::rig {

class LatestPoses final : public PoseSource {
public:
    // A robot whose last pose is older than `staleAfter` wall seconds is lost.
    LatestPoses(int robots, double staleAfter);

    // From the tracker's thread: the poses seen now (nullopt where a robot was not found).
    void publish(const std::vector<std::optional<GroundPose>>& poses);
    // The poses that are fresh now; `now` (the reader's clock) is not used: both sides share the
    // steady clock.
    std::vector<std::optional<GroundPose>> poses(double now) override;

private:
    std::mutex mutex_;
    double staleAfter_;
    std::vector<std::optional<GroundPose>> poses_;
    std::vector<std::chrono::steady_clock::time_point> seenAt_;
};

} // namespace coopdyna::rig
