// Poses through the vision pipeline on the simulated rig: render the scene, track the colour
// markers.
#pragma once

#include "rig/PoseSource.h"
#include "simulation/SimulatedArena.h"
#include "vision/MarkerTracker.h"
#include "vision/SimulatedCamera.h"

#include <opencv2/core.hpp>

namespace coopdyna::rig {

// The first `robots` robots of `markers` (a camera tracks those); std::invalid_argument when it
// describes fewer.
RobotMarkerConfig firstMarkers(const RobotMarkerConfig& markers, int robots);

// Robot r of the arena wears markers.robots[r]. Each call renders the arena's true poses with the
// vision helper's SimulatedCamera and runs the MarkerTracker on the frame (through the camera's own
// homography, as a perfect calibration would give): a robot the tracker does not find is nullopt.
class SimulatedCameraPoseSource final : public PoseSource {
public:
    // Throws std::invalid_argument if there are fewer markers than robots.
    SimulatedCameraPoseSource(const sim::SimulatedArena& arena, const RobotMarkerConfig& markers,
                              SimulatedCameraOptions options);
    std::vector<std::optional<GroundPose>> poses(double now) override;
    const cv::Mat& lastFrame() const { return frame_; }
    const SimulatedCamera& camera() const { return camera_; }

private:
    const sim::SimulatedArena& arena_;
    SimulatedCamera camera_;
    MarkerTracker tracker_;
    cv::Mat frame_;
};

} // namespace coopdyna::rig
