// Loads and saves `.maze` files (the format lives in engine/grid/MazeFormat.h).
#pragma once

#include "grid/Maze.h"

#include <QString>
#include <optional>
#include <string>

namespace coopdyna {

struct MazeLoad {
    std::optional<Maze> maze;
    std::string error; // `FILE:LINE:COL: what is wrong`, or a file error
};

MazeLoad loadMazeFile(const QString& path);

// Writes atomically (a temporary file renamed over the target): a crash never leaves half a maze.
// Returns an empty string on success, else the error.
std::string saveMazeFile(const Maze& maze, const QString& path);

} // namespace coopdyna
