#include "grid/MazeChange.h"

#include <charconv>

namespace coopdyna {

std::optional<MazeChange> mazeChange(const Maze& before, const Maze& after) {
    if (before.shape() != after.shape() || before.cellSide() != after.cellSide() ||
        before.name() != after.name())
        return std::nullopt;
    for (int r = 1; r <= kMaxMarkedHome; ++r)
        if (before.markedHome(r) != after.markedHome(r)) return std::nullopt;
    MazeChange change;
    for (int row = 0; row < before.rows(); ++row)
        for (int col = 0; col < before.cols(); ++col) {
            const Cell c{row, col};
            if (before.isObstacle(c) == after.isObstacle(c)) continue;
            (after.isObstacle(c) ? change.blocked : change.freed).push_back(c);
        }
    if (before.goal() != after.goal()) change.goal = after.goal();
    return change;
}

Maze changedMaze(Maze maze, const MazeChange& change) {
    for (Cell c : change.blocked)
        if (maze.contains(c)) maze.setObstacle(c, true);
    for (Cell c : change.freed)
        if (maze.contains(c)) maze.setObstacle(c, false);
    if (change.goal && maze.contains(*change.goal)) maze.setGoal(*change.goal);
    return maze;
}

std::string cellText(Cell c) {
    return "(" + std::to_string(c.row) + ", " + std::to_string(c.col) + ")";
}

std::string cellsWord(const std::vector<Cell>& cells) {
    std::string word;
    for (Cell c : cells) {
        if (!word.empty()) word += ';';
        word += std::to_string(c.row) + ',' + std::to_string(c.col);
    }
    return word;
}

std::optional<std::vector<Cell>> cellsFromWord(const std::string& word) {
    std::vector<Cell> cells;
    if (word.empty() || word == "_") return cells;
    const char* p = word.data();
    const char* end = p + word.size();
    while (p < end) {
        Cell c;
        auto [q, e1] = std::from_chars(p, end, c.row);
        if (e1 != std::errc() || q == end || *q != ',') return std::nullopt;
        auto [s, e2] = std::from_chars(q + 1, end, c.col);
        if (e2 != std::errc() || c.row < 0 || c.col < 0) return std::nullopt;
        cells.push_back(c);
        if (s == end) break;
        if (*s != ';' || s + 1 == end) return std::nullopt;
        p = s + 1;
    }
    return cells;
}

} // namespace coopdyna
