// A robot's pose on the ground plane (metres, radians): the tracker's output and the controller's
// input.
#pragma once

#include "grid/GridTypes.h"

#include <cmath>

namespace coopdyna {

// Ground frame: origin at the outer corner of cell (0,0); x grows with the column, y with the row;
// heading is measured from +x towards +y.
struct GroundPose {
    double x = 0;
    double y = 0;
    double heading = 0;
};

// The cell that contains a ground point, for cells of side `cellSide`.
inline Cell cellAtGround(double x, double y, double cellSide) {
    return {static_cast<int>(std::floor(y / cellSide)), static_cast<int>(std::floor(x / cellSide))};
}

// The centre of a cell on the ground.
inline GroundPose cellCentre(Cell c, double cellSide) {
    return {(c.col + 0.5) * cellSide, (c.row + 0.5) * cellSide, 0.0};
}

// Angle wrapped to (-pi, pi].
inline double wrapAngle(double a) {
    a = std::remainder(a, 2.0 * M_PI);
    return a <= -M_PI ? a + 2.0 * M_PI : a;
}

} // namespace coopdyna
