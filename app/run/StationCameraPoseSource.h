// The simulated rig's eyes for the operator station: renders the simulated camera, tracks the
// markers through the operator's calibration, and keeps the newest frame, tracked poses and
// tracking time.
#pragma once

#include "rig/PoseSource.h"
#include "simulation/SimulatedArena.h"
#include "vision/MarkerTracker.h"
#include "vision/SimulatedCamera.h"

#include <memory>
#include <opencv2/core.hpp>

namespace coopdyna {

// Frame size of the station's simulated camera (a 4:3 webcam-like view of the arena).
inline constexpr int kStationCameraWidth = 960;
inline constexpr int kStationCameraHeight = 720;

// The camera the simulated rig shows for `maze` (seeded noise, slow lighting), and its true
// image -> ground homography (what a perfect click-calibration gives).
SimulatedCameraOptions stationCameraOptions(const Maze& maze, std::uint64_t seed);
PlaneHomography stationCameraHomography(const Maze& maze);

class StationCameraPoseSource final : public rig::PoseSource {
public:
    // `imageToGround` is the calibration the tracker uses (the operator's, or the camera's own).
    // Throws std::invalid_argument if there are fewer markers than robots.
    StationCameraPoseSource(const sim::SimulatedArena& arena, const RobotMarkerConfig& markers,
                            SimulatedCameraOptions options, const CameraGroundMap& imageToGround);

    // Renders the arena's true poses and tracks them; all lost while the camera is "gone".
    std::vector<std::optional<GroundPose>> poses(double now) override;

    void setCalibration(const CameraGroundMap& imageToGround);
    // Tests and fault drills: the camera delivers nothing (unplugged) until restored.
    void setCameraGone(bool gone) { gone_ = gone; }
    bool cameraGone() const { return gone_; }
    // Fault drill (tests): robot `robot` (1-based) is found in only one of every `keepOneIn`
    // frames, as with a partly covered marker; 1 restores it.
    void setTrackingDropout(int robot, int keepOneIn);

    const cv::Mat& lastFrame() const { return frame_; }
    long frameCount() const { return frames_; }
    double lastTrackingMs() const { return trackingMs_; }
    const std::vector<std::optional<GroundPose>>& lastPoses() const { return last_; }
    // Per robot (0-based): the frames in which the tracker found it, since construction.
    const std::vector<long>& trackedFrames() const { return tracked_; }

private:
    const sim::SimulatedArena& arena_;
    SimulatedCamera camera_;
    std::unique_ptr<MarkerTracker> tracker_;
    cv::Mat frame_;
    long frames_ = 0;
    double trackingMs_ = 0;
    bool gone_ = false;
    std::vector<std::optional<GroundPose>> last_;
    std::vector<long> tracked_;
    std::vector<int> keepOneIn_;
};

} // namespace coopdyna
