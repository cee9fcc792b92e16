// The arena as the operator defines it: obstacle cells, the goal, robot homes and the cell side.
#pragma once

#include "grid/GridTypes.h"

#include <optional>
#include <string>
#include <vector>

namespace coopdyna {

inline constexpr int kMaxMazeSide = 1000;
inline constexpr int kMaxMarkedHome = 9; // homes `S` (robot 1) and `2`..`9` in a .maze file
inline constexpr int kMaxRobots = 64;

class Maze {
public:
    Maze() = default;
    Maze(int rows, int cols, double cellSide = 0.25);

    const GridShape& shape() const { return shape_; }
    int rows() const { return shape_.rows(); }
    int cols() const { return shape_.cols(); }
    bool contains(Cell c) const { return shape_.contains(c); }

    // Outside the grid counts as an obstacle: a robot can never go there.
    bool isObstacle(Cell c) const { return !contains(c) || obstacles_[shape_.indexOf(c)] != 0; }
    bool isFree(Cell c) const { return !isObstacle(c); }
    void setObstacle(Cell c, bool obstacle);

    Cell goal() const { return goal_; }
    void setGoal(Cell c) { goal_ = c; }

    // Marked home of robot `robot` (1-based; 1 is `S`), if the maze marks one.
    std::optional<Cell> markedHome(int robot) const;
    void setMarkedHome(int robot, std::optional<Cell> home);

    double cellSide() const { return cellSide_; }
    void setCellSide(double metres) { cellSide_ = metres; }
    const std::string& name() const { return name_; }
    void setName(std::string name) { name_ = std::move(name); }

    friend bool operator==(const Maze&, const Maze&) = default;

private:
    GridShape shape_;
    std::vector<unsigned char> obstacles_;
    Cell goal_;
    std::vector<std::optional<Cell>> markedHomes_ =
        std::vector<std::optional<Cell>>(kMaxMarkedHome);
    double cellSide_ = 0.25;
    std::string name_;
};

// Homes of robots 1..count: the marked ones, and for the others the free cells nearest to `S`
// (breadth-first, ties row-major), never the goal or another home. Empty if there is no room.
std::vector<Cell> robotHomes(const Maze& maze, int count);

// Length in steps of the shortest obstacle-free path, or nullopt if `to` cannot be reached.
std::optional<int> shortestPathLength(const Maze& maze, Cell from, Cell to);

} // namespace coopdyna
