// A corridor S . . G (1 x 4 cells of 0.25 m): short trials on the rig, still a real maze for the
// learner (walls all round).
#pragma once

#include "grid/Maze.h"

namespace coopdyna::testing {

inline Maze corridorMaze() {
    Maze m(1, 4, 0.25);
    m.setMarkedHome(1, Cell{0, 0});
    m.setGoal({0, 3});
    return m;
}

} // namespace coopdyna::testing
