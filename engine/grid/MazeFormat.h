// Reads and writes the `.maze` text format (README, "The .maze format").
#pragma once

#include "grid/Maze.h"

#include <stdexcept>
#include <string>
#include <string_view>

namespace coopdyna {

// A violation of the format, located in the text (1-based line and column).
class MazeFormatError : public std::runtime_error {
public:
    MazeFormatError(const std::string& source, int line, int column, const std::string& what);
    int line() const { return line_; }
    int column() const { return column_; }

private:
    int line_;
    int column_;
};

// Parses `text`; `source` names it in errors (`source:line:col: problem`). Throws MazeFormatError.
Maze parseMaze(std::string_view text, const std::string& source);

// The canonical text of a maze; parseMaze(formatMaze(m)) == m.
std::string formatMaze(const Maze& maze);

} // namespace coopdyna
