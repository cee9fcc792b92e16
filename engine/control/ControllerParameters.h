// The tunable gains and limits of the rig's position and heading controller (paper, section 3.4).
#pragma once

#include <optional>
#include <string>

namespace coopdyna {

struct ControllerParameters {
    // On/off position control: drive while farther than this from the target cell's centre (m).
    double arrivalRadius = 0.03;
    // PID heading control: differential (fraction of full voltage) per radian of heading error.
    double kp = 0.6;
    double ki = 0.15; // per radian-second
    double kd = 0.03; // per radian per second
    // Anti-windup: the integral term alone never exceeds this differential.
    double integralLimit = 0.2;
    double maxDifferential = 0.5;
    // Where the paper is silent: with a heading error larger than this (rad) the common mode is off
    // and the robot turns on the spot, so a robot facing away never leaves the corridor between
    // the two cells (docs/rig.md).
    double turnInPlaceAngle = 0.5;
};

// What is wrong with the parameters, or nullopt if they are usable.
std::optional<std::string> validate(const ControllerParameters& p);

} // namespace coopdyna
