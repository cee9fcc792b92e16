// Where a robot's map and the true maze disagree: the cells its map has wrong after the world
// changed (GridExecutor::changeMaze), for the world-models dock and the robots table.
#pragma once

#include "grid/GridTypes.h"
#include "grid/Maze.h"
#include "learning/WorldModel.h"

#include <vector>

namespace coopdyna {

struct StaleCell {
    Cell cell;
    CellKnowledge believed; // Free or Obstacle: what the map holds, the opposite of the maze
    bool operator==(const StaleCell&) const = default;
};

// The cells `model` holds for obstacles that are free in `maze`, and the cells it holds for free
// that are obstacles, in row-major order; unknown cells are not stale. Empty when the shapes
// differ (the map is not of this maze).
std::vector<StaleCell> staleCells(const WorldModel& model, const Maze& maze);

// Whether the goal `model` holds is not the maze's goal (a goal it does not know is not stale).
bool staleGoal(const WorldModel& model, const Maze& maze);

} // namespace coopdyna
