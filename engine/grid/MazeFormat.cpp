#include "grid/MazeFormat.h"

#include <charconv>
#include <cmath>
#include <sstream>
#include <vector>

namespace coopdyna {

MazeFormatError::MazeFormatError(const std::string& source, int line, int column,
                                 const std::string& what)
    : std::runtime_error(source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                         what),
      line_(line), column_(column) {}

namespace {

std::string_view trimRight(std::string_view s) {
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
        s.remove_suffix(1);
    return s;
}

std::string_view trimLeft(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
        s.remove_prefix(1);
    return s;
}

struct Position {
    int line;
    int column;
};

} // namespace

Maze parseMaze(std::string_view text, const std::string& source) {
    auto fail = [&](int line, int column, const std::string& what) -> MazeFormatError {
        return MazeFormatError(source, line, column, what);
    };

    std::vector<std::string_view> rows;
    std::vector<int> rowLines;
    std::string name;
    double cellSide = 0.25;
    int lineNo = 0;
    std::size_t pos = 0;
    while (pos <= text.size()) {
        const std::size_t end = std::min(text.find('\n', pos), text.size());
        std::string_view line = text.substr(pos, end - pos);
        ++lineNo;
        pos = end + 1;
        if (end == text.size() && line.empty()) break;
        if (!line.empty() && line.front() == ';') {
            const std::string_view body = trimLeft(line.substr(1));
            auto value = [&](std::string_view key) -> std::optional<std::string_view> {
                if (body.substr(0, key.size()) != key) return std::nullopt;
                return trimRight(trimLeft(body.substr(key.size())));
            };
            if (auto v = value("name:")) {
                name = std::string(*v);
            } else if (auto v = value("cell:")) {
                const int column = static_cast<int>(v->data() - line.data()) + 1;
                double side = 0;
                const auto [ptr, ec] = std::from_chars(v->data(), v->data() + v->size(), side);
                if (v->empty() || ec != std::errc() || ptr != v->data() + v->size() ||
                    !std::isfinite(side) || side <= 0)
                    throw fail(lineNo, column,
                               "cell side must be a positive number of metres, got '" +
                                   std::string(*v) + "'");
                cellSide = side;
            }
            continue;
        }
        line = trimRight(line);
        if (line.empty()) continue;
        if (static_cast<int>(rows.size()) == kMaxMazeSide)
            throw fail(lineNo, 1, "more than 1000 rows");
        if (static_cast<int>(line.size()) > kMaxMazeSide)
            throw fail(lineNo, kMaxMazeSide + 1, "more than 1000 columns");
        if (!rows.empty() && line.size() != rows.front().size()) {
            const int column = static_cast<int>(std::min(line.size(), rows.front().size())) + 1;
            throw fail(lineNo, column,
                       "row has " + std::to_string(line.size()) + " cells, expected " +
                           std::to_string(rows.front().size()) + " like line " +
                           std::to_string(rowLines.front()));
        }
        rows.push_back(line);
        rowLines.push_back(lineNo);
    }
    const int lastLine = std::max(1, lineNo - (text.empty() || text.back() == '\n' ? 1 : 0));
    if (rows.empty()) throw fail(lastLine, 1, "no grid rows");

    Maze maze(static_cast<int>(rows.size()), static_cast<int>(rows.front().size()), cellSide);
    maze.setName(name);
    std::optional<Position> goalAt;
    std::vector<std::optional<Position>> homeAt(kMaxMarkedHome);
    for (int r = 0; r < maze.rows(); ++r) {
        for (int c = 0; c < maze.cols(); ++c) {
            const char ch = rows[r][c];
            const Position here{rowLines[r], c + 1};
            switch (ch) {
            case '.':
                break;
            case '#':
                maze.setObstacle({r, c}, true);
                break;
            case 'G':
                if (goalAt)
                    throw fail(here.line, here.column,
                               "second goal 'G' (the first is at " + std::to_string(goalAt->line) +
                                   ":" + std::to_string(goalAt->column) + ")");
                goalAt = here;
                maze.setGoal({r, c});
                break;
            default: {
                const int robot = ch == 'S' ? 1 : (ch >= '2' && ch <= '9' ? ch - '0' : 0);
                if (robot == 0) {
                    std::string shown =
                        (ch >= 32 && ch < 127)
                            ? std::string(1, ch)
                            : "\\x" + std::to_string(static_cast<unsigned char>(ch));
                    throw fail(here.line, here.column,
                               "unexpected character '" + shown + "' (cells are . # G S or 2-9)");
                }
                if (auto& seen = homeAt[robot - 1])
                    throw fail(here.line, here.column,
                               "second home of robot " + std::to_string(robot) +
                                   " (the first is at " + std::to_string(seen->line) + ":" +
                                   std::to_string(seen->column) + ")");
                homeAt[robot - 1] = here;
                maze.setMarkedHome(robot, Cell{r, c});
            }
            }
        }
    }
    if (!goalAt) throw fail(lastLine, 1, "no goal 'G' in the maze");
    if (!homeAt[0]) throw fail(lastLine, 1, "no home 'S' of robot 1 in the maze");
    for (int robot = 1; robot <= kMaxMarkedHome; ++robot) {
        const auto home = maze.markedHome(robot);
        if (home && !shortestPathLength(maze, *home, maze.goal()))
            throw fail(homeAt[robot - 1]->line, homeAt[robot - 1]->column,
                       "home of robot " + std::to_string(robot) + " cannot reach the goal");
    }
    return maze;
}

std::string formatMaze(const Maze& maze) {
    std::ostringstream out;
    if (!maze.name().empty()) out << "; name: " << maze.name() << '\n';
    char side[32];
    const auto end = std::to_chars(side, side + sizeof side, maze.cellSide()).ptr;
    out << "; cell: " << std::string_view(side, end - side) << '\n';
    for (int r = 0; r < maze.rows(); ++r) {
        for (int c = 0; c < maze.cols(); ++c) {
            const Cell cell{r, c};
            char ch = maze.isObstacle(cell) ? '#' : '.';
            if (cell == maze.goal()) ch = 'G';
            for (int robot = 1; robot <= kMaxMarkedHome; ++robot)
                if (maze.markedHome(robot) == cell)
                    ch = robot == 1 ? 'S' : static_cast<char>('0' + robot);
            out << ch;
        }
        out << '\n';
    }
    return out.str();
}

} // namespace coopdyna
