// Reads the MovingAI benchmark's `.map` grids (Sturtevant 2012) into a Maze with a home and a goal.
#pragma once

#include "grid/Maze.h"

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace coopdyna {

// A violation of the .map format, located by its 1-based line: `source:line: what is wrong`.
class MapFormatError : public std::runtime_error {
public:
    MapFormatError(const std::string& source, int line, const std::string& what);
    int line() const { return line_; }

private:
    int line_;
};

// Where the robots start and end on an imported map; unset means the defaults below.
struct MapEndpoints {
    std::optional<Cell> home;
    std::optional<Cell> goal;
};

// Parses `type octile`, `height H`, `width W`, `map`, then H rows of W cells: `@ T O W` are
// obstacles, `. G S` free (the letters of the format itself; they mark no home or goal). Only the
// largest 4-connected free region is kept (ties: the one with the first cell in row-major order);
// every other free cell becomes an obstacle. The home is `endpoints.home` or else the region's cell
// with the smallest row + column (ties: smaller row); the goal is `endpoints.goal` or else the
// region's cell farthest from the home by breadth-first distance (ties: larger row, then larger
// column). The maze is named after `name`. Throws MapFormatError (a given home or goal that is not
// in the kept region, like a map without two connected free cells, is reported on the `map` line).
Maze parseMovingAiMap(std::string_view text, const std::string& source, const std::string& name,
                      const MapEndpoints& endpoints = {});

} // namespace coopdyna
