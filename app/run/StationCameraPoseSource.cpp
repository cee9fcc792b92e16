#include "StationCameraPoseSource.h"

#include "rig/CameraPoseSource.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace coopdyna {

SimulatedCameraOptions stationCameraOptions(const Maze& maze, std::uint64_t seed) {
    SimulatedCameraOptions o;
    o.width = kStationCameraWidth;
    o.height = kStationCameraHeight;
    o.groundToImage = overheadGroundToImage(maze, o.width, o.height);
    o.seed = seed;
    return o;
}

PlaneHomography stationCameraHomography(const Maze& maze) {
    return PlaneHomography(
        overheadGroundToImage(maze, kStationCameraWidth, kStationCameraHeight).inverse());
}

StationCameraPoseSource::StationCameraPoseSource(const sim::SimulatedArena& arena,
                                                 const RobotMarkerConfig& markers,
                                                 SimulatedCameraOptions options,
                                                 const CameraGroundMap& imageToGround)
    : arena_(arena), camera_(arena.maze(), rig::firstMarkers(markers, arena.robotCount()), options),
      tracker_(std::make_unique<MarkerTracker>(camera_.markers(), imageToGround)),
      last_(static_cast<std::size_t>(arena.robotCount())), tracked_(last_.size(), 0),
      keepOneIn_(last_.size(), 1) {}

void StationCameraPoseSource::setTrackingDropout(int robot, int keepOneIn) {
    if (robot >= 1 && robot <= static_cast<int>(keepOneIn_.size()))
        keepOneIn_[static_cast<std::size_t>(robot - 1)] = std::max(1, keepOneIn);
}

void StationCameraPoseSource::setCalibration(const CameraGroundMap& imageToGround) {
    tracker_ = std::make_unique<MarkerTracker>(camera_.markers(), imageToGround);
}

std::vector<std::optional<GroundPose>> StationCameraPoseSource::poses(double now) {
    std::vector<std::optional<GroundPose>> out(static_cast<std::size_t>(arena_.robotCount()));
    if (gone_) {
        last_ = out;
        return out;
    }
    std::vector<GroundPose> truth;
    for (int r = 0; r < arena_.robotCount(); ++r)
        truth.push_back(arena_.robot(r).pose());
    frame_ = camera_.render(truth, now);
    ++frames_;
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<RobotObservation> seen = tracker_->track(frame_, now);
    trackingMs_ =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    for (std::size_t i = 0; i < seen.size() && i < out.size(); ++i)
        if (seen[i].found && frames_ % keepOneIn_[i] == 0) {
            out[i] = seen[i].pose;
            ++tracked_[i];
        }
    last_ = out;
    return out;
}

} // namespace coopdyna
