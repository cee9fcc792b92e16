// Breadth-first search over the joint positions of two to four robots: the shortest sequence of
// synchronous steps (each robot moves or waits) that brings every robot into its accepted cells,
// never two in one cell, never a swap. The exact local step of the yield rule (docs/team-rules.md).
#pragma once

#include "grid/GridTypes.h"

#include <cstdint>
#include <vector>

namespace coopdyna {

struct JointSearchRobot {
    Cell start;
    std::vector<std::uint8_t> passable; // per cell index: may this robot be there
    std::vector<std::uint8_t> accept;   // per cell index: the robot's goal; empty: anywhere will do
};

struct JointSearchProblem {
    GridShape shape;
    std::vector<JointSearchRobot> robots; // 1 to 4
    std::vector<Cell> fixed;              // other robots: they stand still during the search
    int nodeLimit = 100000;               // joint states expanded at most
    int maxCells = 300;                   // the search keeps to this many cells nearest the robots
};

// The joint positions after each step (the start excluded), or empty if no sequence was found
// within the limits (or the start already satisfies every robot). The joint state table is dense:
// keep maxCells^robots small (300^2, 40^3, 16^4).
std::vector<std::vector<Cell>> findJointPath(const JointSearchProblem& problem);

} // namespace coopdyna
