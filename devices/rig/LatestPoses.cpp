#include "rig/LatestPoses.h"

#include <cstdio>

namespace coopdyna::rig {

LatestPoses::LatestPoses(int robots, double staleAfter)
    : staleAfter_(staleAfter), poses_(static_cast<std::size_t>(robots)),
      seenAt_(static_cast<std::size_t>(robots)) {}

void LatestPoses::publish(const std::vector<std::optional<GroundPose>>& poses,
                          long long capturedNs) {
    const auto time = std::chrono::steady_clock::now();
    const std::lock_guard lock(mutex_);
    frameAt_ = time;
    capturedNs_ = capturedNs;
    cameraError_.clear();
    for (std::size_t r = 0; r < poses.size() && r < poses_.size(); ++r)
        if (poses[r]) {
            poses_[r] = poses[r];
            seenAt_[r] = time;
        }
}

std::vector<std::optional<GroundPose>> LatestPoses::poses(double) {
    const auto now = std::chrono::steady_clock::now();
    const std::lock_guard lock(mutex_);
    readNs_ = capturedNs_;
    std::vector<std::optional<GroundPose>> out(poses_.size());
    for (std::size_t r = 0; r < poses_.size(); ++r)
        if (poses_[r] && std::chrono::duration<double>(now - seenAt_[r]).count() <= staleAfter_)
            out[r] = poses_[r];
    // Same instant as the robots' staleness: when frames stop, the robots seen in the last frame
    // and the camera go stale together, so the pause they cause names the camera.
    if (!cameraError_.empty())
        fault_ = "camera: " + cameraError_;
    else if (!frameAt_)
        fault_ = "camera: no frame yet";
    else if (std::chrono::duration<double>(now - *frameAt_).count() > staleAfter_) {
        char text[64];
        std::snprintf(text, sizeof text, "camera: no frame for more than %g s", staleAfter_);
        fault_ = text;
    } else
        fault_.clear();
    return out;
}

void LatestPoses::reportCameraError(const std::string& message) {
    const std::lock_guard lock(mutex_);
    cameraError_ = message;
}

long long LatestPoses::newestFrameNs() const {
    const std::lock_guard lock(mutex_);
    return readNs_;
}

std::string LatestPoses::fault() const {
    const std::lock_guard lock(mutex_);
    return fault_;
}

} // namespace coopdyna::rig
