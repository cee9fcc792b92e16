// A robot's own map of the arena (paper, section 3.2): learned from its steps, its sensing and
// what other robots tell it; the Dyna planner's model of the world.
#pragma once

#include "grid/GridTypes.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace coopdyna {

enum class CellKnowledge : std::uint8_t { Unknown = 0, Free = 1, Obstacle = 2 };

class WorldModel {
public:
    WorldModel() = default;
    WorldModel(GridShape shape, Cell home);

    const GridShape& shape() const { return shape_; }
    CellKnowledge knowledge(Cell c) const { return cells_[shape_.indexOf(c)]; }
    CellKnowledge knowledge(int cellIndex) const { return cells_[cellIndex]; }
    bool knownObstacle(int cellIndex) const { return cells_[cellIndex] == CellKnowledge::Obstacle; }
    // Outside the grid or a known obstacle: the model predicts that a move there stays put.
    bool blocks(Cell c) const {
        return !shape_.contains(c) || cells_[shape_.indexOf(c)] == CellKnowledge::Obstacle;
    }

    // Returns true if this is news (the cell was not known free before). A known obstacle that
    // the robot has just entered is free from now on: the world changed (GridExecutor::changeMaze)
    // and the map follows what the robot senses, the other way as well (markBlocked).
    bool markFree(Cell c);
    // Marks an unknown cell an obstacle (a checkpoint's map, a test's set-up); a cell known free
    // is left as it is: a free cell that turns out blocked goes through markBlocked(). Returns
    // true if this is news.
    bool markObstacle(Cell c);
    // A step into `c` was blocked: `c` is an obstacle from now on even if it was known free (on
    // the rig a robot that has finished its trials parks in a free cell and stays there for the
    // rest of the run, docs/rig.md, "Parking"; anywhere, the operator or a scripted change may
    // have made it an obstacle). Home and goal stay free. Returns true if this is news.
    bool markBlocked(Cell c);
    bool markGoal(Cell c);
    // The robot entered the cell its map held for the goal and it was not the goal (the goal was
    // moved): the goal is unknown again. Returns true if a goal was known.
    bool forgetGoal();

    std::optional<Cell> goal() const { return goal_; }
    Cell home() const { return home_; }

    // Cells known to be free (visited or reported), in the order they became known: the states
    // that hypothetical steps start from.
    const std::vector<int>& knownFree() const { return knownFree_; }
    // Grows with every change of the map (for caches of what is derived from it).
    std::uint64_t revision() const { return revision_; }
    // Grows with every new obstacle or goal only: what does not depend on which cells are known
    // free (the dead ends, where unknown cells count as open) is cached against it.
    std::uint64_t obstacleRevision() const { return obstacleRevision_; }
    bool operator==(const WorldModel& o) const {
        return shape_ == o.shape_ && home_ == o.home_ && cells_ == o.cells_ &&
               knownFree_ == o.knownFree_ && goal_ == o.goal_;
    }

private:
    GridShape shape_;
    Cell home_;
    std::vector<CellKnowledge> cells_;
    std::vector<int> knownFree_;
    std::optional<Cell> goal_;
    std::uint64_t revision_ = 0;
    std::uint64_t obstacleRevision_ = 0;
};

} // namespace coopdyna
