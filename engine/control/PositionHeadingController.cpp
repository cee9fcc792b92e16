#include "control/PositionHeadingController.h"

#include <algorithm>
#include <cmath>

namespace coopdyna {

std::optional<std::string> validate(const ControllerParameters& p) {
    auto bad = [](double v) { return !std::isfinite(v) || v < 0; };
    if (bad(p.arrivalRadius) || p.arrivalRadius == 0) return "arrival radius must be positive";
    if (bad(p.kp) || bad(p.ki) || bad(p.kd)) return "PID gains must be non-negative numbers";
    if (bad(p.integralLimit)) return "integral limit must be non-negative";
    if (bad(p.maxDifferential) || p.maxDifferential == 0 || p.maxDifferential > 1)
        return "max differential must be in (0, 1]";
    if (bad(p.turnInPlaceAngle) || p.turnInPlaceAngle == 0 || p.turnInPlaceAngle > M_PI)
        return "turn-in-place angle must be in (0, pi]";
    return std::nullopt;
}

bool PositionHeadingController::arrived(const GroundPose& pose, const GroundPose& target) const {
    return std::hypot(target.x - pose.x, target.y - pose.y) <= params_.arrivalRadius;
}

void PositionHeadingController::reset() {
    integral_ = 0.0;
    previousError_ = 0.0;
    hasPrevious_ = false;
}

DriveCommand PositionHeadingController::update(const GroundPose& pose, const GroundPose& target,
                                               double dt) {
    if (arrived(pose, target)) {
        reset();
        return DriveCommand::stop();
    }
    const double bearing = std::atan2(target.y - pose.y, target.x - pose.x);
    const double error = wrapAngle(bearing - pose.heading);
    const bool timed = hasPrevious_ && dt > 0 && std::isfinite(dt);
    const double derivative = timed ? wrapAngle(error - previousError_) / dt : 0.0;

    const double unsaturated = params_.kp * error + integral_ + params_.kd * derivative;
    // Anti-windup (conditional integration): the integral grows only while the output is not
    // saturated in the direction of the error, and it is clamped on its own as well.
    const bool saturated = std::abs(unsaturated) >= params_.maxDifferential &&
                           std::signbit(unsaturated) == std::signbit(error);
    if (timed && !saturated)
        integral_ = std::clamp(integral_ + params_.ki * error * dt, -params_.integralLimit,
                               params_.integralLimit);
    previousError_ = error;
    hasPrevious_ = true;

    const double out = params_.kp * error + integral_ + params_.kd * derivative;
    DriveCommand c;
    c.differential = std::clamp(out, -params_.maxDifferential, params_.maxDifferential);
    c.drive = std::abs(error) <= params_.turnInPlaceAngle;
    return c;
}

} // namespace coopdyna
