#include "rig/CameraPoseSource.h"

#include <stdexcept>

namespace coopdyna::rig {

RobotMarkerConfig firstMarkers(const RobotMarkerConfig& markers, int robots) {
    if (static_cast<int>(markers.robots.size()) < robots)
        throw std::invalid_argument("the marker configuration has " +
                                    std::to_string(markers.robots.size()) +
                                    " robots; the rig needs " + std::to_string(robots));
    RobotMarkerConfig out = markers;
    out.robots.resize(static_cast<std::size_t>(robots));
    return out;
}

SimulatedCameraPoseSource::SimulatedCameraPoseSource(const sim::SimulatedArena& arena,
                                                     const RobotMarkerConfig& markers,
                                                     SimulatedCameraOptions options)
    : arena_(arena), camera_(arena.maze(), firstMarkers(markers, arena.robotCount()), options),
      tracker_(camera_.markers(), camera_.groundMap()) {}

std::vector<std::optional<GroundPose>> SimulatedCameraPoseSource::poses(double now) {
    std::vector<GroundPose> truth;
    for (int r = 0; r < arena_.robotCount(); ++r)
        truth.push_back(arena_.robot(r).pose());
    frame_ = camera_.render(truth, now);
    std::vector<std::optional<GroundPose>> out;
    for (const RobotObservation& o : tracker_.track(frame_, now))
        out.push_back(o.found ? std::optional<GroundPose>(o.pose) : std::nullopt);
    return out;
}

} // namespace coopdyna::rig
