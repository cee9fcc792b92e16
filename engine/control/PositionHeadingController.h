// One robot's controller (paper, section 3.4): on/off position control plus PID heading control.
#pragma once

#include "control/ControllerParameters.h"
#include "control/DriveCommand.h"
#include "geometry/GroundPose.h"

namespace coopdyna {

class PositionHeadingController {
public:
    explicit PositionHeadingController(ControllerParameters params = {}) : params_(params) {}

    const ControllerParameters& parameters() const { return params_; }

    // True when `pose` is within the arrival radius of `target`: the drive, and the real step, end.
    bool arrived(const GroundPose& pose, const GroundPose& target) const;

    // The command for the tracked `pose` towards the point `target`, `dt` seconds after the
    // previous update (the first update after reset() has no derivative or integral history).
    DriveCommand update(const GroundPose& pose, const GroundPose& target, double dt);

    // Forgets the integral and derivative history (a new drive, or after a pause).
    void reset();

private:
    ControllerParameters params_;
    double integral_ = 0.0;
    double previousError_ = 0.0;
    bool hasPrevious_ = false;
};

} // namespace coopdyna
