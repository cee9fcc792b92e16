// Loads and saves `.maze` files (the format lives in engine/grid/MazeFormat.h).
#pragma once

#include "grid/Maze.h"
#include "grid/MovingAiMap.h"

#include <QString>
#include <optional>
#include <string>

namespace coopdyna {

struct MazeLoad {
    std::optional<Maze> maze;
    std::string error; // `FILE:LINE:COL: what is wrong`, or a file error
};

// A path ending in `.map` is read as a MovingAI benchmark map with the default home and goal
// (grid/MovingAiMap.h; errors `FILE:LINE: what is wrong`), anything else as a `.maze`.
MazeLoad loadMazeFile(const QString& path);

// A MovingAI `.map` with the given home and goal (unset: the defaults), named after the file.
MazeLoad loadMovingAiMapFile(const QString& path, const MapEndpoints& endpoints = {});

// Writes atomically (a temporary file renamed over the target): a crash never leaves half a maze.
// Returns an empty string on success, else the error.
std::string saveMazeFile(const Maze& maze, const QString& path);

} // namespace coopdyna
