#include "rig/LatestPoses.h"

namespace coopdyna::rig {

LatestPoses::LatestPoses(int robots, double staleAfter)
    : staleAfter_(staleAfter), poses_(static_cast<std::size_t>(robots)),
      seenAt_(static_cast<std::size_t>(robots)) {}

void LatestPoses::publish(const std::vector<std::optional<GroundPose>>& poses) {
    const auto time = std::chrono::steady_clock::now();
    const std::lock_guard lock(mutex_);
    for (std::size_t r = 0; r < poses.size() && r < poses_.size(); ++r)
        if (poses[r]) {
            poses_[r] = poses[r];
            seenAt_[r] = time;
        }
}

std::vector<std::optional<GroundPose>> LatestPoses::poses(double) {
    const auto now = std::chrono::steady_clock::now();
    const std::lock_guard lock(mutex_);
    std::vector<std::optional<GroundPose>> out(poses_.size());
    for (std::size_t r = 0; r < poses_.size(); ++r)
        if (poses_[r] && std::chrono::duration<double>(now - seenAt_[r]).count() <= staleAfter_)
            out[r] = poses_[r];
    return out;
}

} // namespace coopdyna::rig
