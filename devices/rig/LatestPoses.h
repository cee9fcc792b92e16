// A thread-safe pose source: the tracker publishes, the supervisor reads; stale poses count as
// lost.
#pragma once

#include "rig/PoseSource.h"

#include <chrono>
#include <mutex>
#include <optional>
#include <string>

namespace coopdyna::rig {

class LatestPoses final : public PoseSource {
public:
    // A robot whose last pose is older than `staleAfter` wall seconds is lost.
    LatestPoses(int robots, double staleAfter);

    // From the tracker's thread, once per camera frame: the poses seen in it (nullopt where a robot
    // was not found). A frame also clears a reported camera error.
    // `capturedNs`: when the frame was captured (steady clock ns; 0 = not known).
    void publish(const std::vector<std::optional<GroundPose>>& poses, long long capturedNs = 0);
    // From the capture side: the camera failed (stream ended, cannot open); kept until a frame
    // comes again.
    void reportCameraError(const std::string& message);
    // The poses that are fresh now; `now` (the reader's clock) is not used: both sides share the
    // steady clock.
    std::vector<std::optional<GroundPose>> poses(double now) override;
    // At the last poses() call: "camera: MESSAGE" after a reported error, "camera: no frame for
    // more than S s" when frames stopped (stalled stream), "camera: no frame yet"; else empty.
    std::string fault() const override;
    long long newestFrameNs() const override;

private:
    mutable std::mutex mutex_;
    double staleAfter_;
    std::vector<std::optional<GroundPose>> poses_;
    std::vector<std::chrono::steady_clock::time_point> seenAt_;
    std::optional<std::chrono::steady_clock::time_point> frameAt_;
    std::string cameraError_;
    std::string fault_;
    long long capturedNs_ = 0; // of the newest frame published
    long long readNs_ = 0;     // of the newest frame at the last poses() call
};

} // namespace coopdyna::rig
