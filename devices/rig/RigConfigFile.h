// Robot physics and controller settings read from a JSON file (`--robots-config`), with named
// errors.
#pragma once

#include "control/ControllerParameters.h"
#include "simulation/DifferentialDriveRobot.h"
#include "vision/RobotMarkerConfig.h"

#include <QString>
#include <optional>

namespace coopdyna::rig {

struct RobotsConfig {
    sim::RobotPhysics physics;
    ControllerParameters controller;
};

struct RobotsConfigLoad {
    std::optional<RobotsConfig> config;
    QString error; // "FILE: what is wrong" when config is empty
};

// {"physics": {"wheelBase": m, "topSpeed": m/s, "motorTau": s, "cruise": 0..1, "bodyRadius": m,
//  "speedNoise": relative, "watchdog": s},
//  "controller": {"arrivalRadius": m, "kp": .., "ki": .., "kd": .., "integralLimit": ..,
//  "maxDifferential": 0..1, "turnInPlaceAngle": rad}}; every key optional, unknown keys refused.
// The same robots.json may hold the tracker's "marker" and "robots" sections (vision); they are
// left to the marker configuration's reader.
RobotsConfigLoad loadRobotsConfig(const QString& path);
RobotsConfigLoad parseRobotsConfig(const QByteArray& json, const QString& nameForErrors);

// The whole robots file (`--robots-config`) in one read, within the input limit of
// files/TextFileReader.h: physics and controller (above), and the markers when it has a "robots"
// section (vision's format; without one, `markers` is empty and the caller keeps its defaults).
// The one loader of the GUI, the CLI and coopdyna-robotsim.
struct RobotsFileLoad {
    std::optional<RobotsConfig> config;
    std::optional<RobotMarkerConfig> markers;
    QString error; // "FILE: what is wrong" (the first problem) when config is empty
};
RobotsFileLoad loadRobotsFile(const QString& path);

} // namespace coopdyna::rig
