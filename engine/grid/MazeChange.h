// What an edit of the world during a run changed: cells that became obstacles, cells that became
// free, and the goal's new cell (the part of a maze an operator may edit while a team learns).
#pragma once

#include "grid/Maze.h"

#include <optional>
#include <string>
#include <vector>

namespace coopdyna {

struct MazeChange {
    std::vector<Cell> blocked; // free before, obstacles after (row-major)
    std::vector<Cell> freed;   // obstacles before, free after (row-major)
    std::optional<Cell> goal;  // the goal moved here
    bool empty() const { return blocked.empty() && freed.empty() && !goal; }
    friend bool operator==(const MazeChange&, const MazeChange&) = default;
};

// The change from `before` to `after`; nullopt when they differ in more than obstacles and the
// goal (size, cell side, name, marked homes), which no run can take.
std::optional<MazeChange> mazeChange(const Maze& before, const Maze& after);
// `maze` with `change` applied (cells outside the grid are ignored).
Maze changedMaze(Maze maze, const MazeChange& change);

// "(2, 3)": a cell as the operator reads it (row, column), 0-based as everywhere in the station.
std::string cellText(Cell c);
// "2,3;2,4": cells as one word (events.log); parsed back by cellsFromWord (nullopt if not that).
std::string cellsWord(const std::vector<Cell>& cells);
std::optional<std::vector<Cell>> cellsFromWord(const std::string& word);

} // namespace coopdyna
