// What the controller sends one robot (paper, section 3.4): on/off common-mode drive plus a
// differential.
#pragma once

#include <algorithm>

namespace coopdyna {

struct DriveCommand {
    // Common mode on: both wheels get the robot's cruise voltage (on/off position control).
    bool drive = false;
    // Differential in units of full voltage, [-1, 1]: added to the right wheel and subtracted from
    // the left, so a positive value turns the heading from +x towards +y (it increases it).
    double differential = 0.0;

    static DriveCommand stop() { return {}; }
    friend bool operator==(const DriveCommand&, const DriveCommand&) = default;
};

// Wheel voltages (fractions of full voltage, [-1, 1]) from a command and the robot's cruise level.
struct WheelVoltages {
    double left = 0.0;
    double right = 0.0;
};

inline WheelVoltages wheelVoltages(const DriveCommand& c, double cruise) {
    const double common = c.drive ? cruise : 0.0;
    const double d = std::clamp(c.differential, -1.0, 1.0);
    return {std::clamp(common - d, -1.0, 1.0), std::clamp(common + d, -1.0, 1.0)};
}

} // namespace coopdyna
