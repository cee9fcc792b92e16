// Seeded maze generators whose output always satisfies the .maze format's rules.
#pragma once

#include "grid/Maze.h"

#include <cstdint>
#include <optional>
#include <string>

namespace coopdyna {

enum class MazeKind { Random, Perfect, Rooms };

const char* mazeKindName(MazeKind kind);
std::optional<MazeKind> mazeKindFromName(const std::string& name);

struct MazeGeneratorSettings {
    MazeKind kind = MazeKind::Random;
    int rows = 20;
    int cols = 20;
    double density = 0.25; // random: obstacle probability; rooms: ignored; perfect: ignored
    int robots = 1;        // the maze must have room for this many homes
    std::uint64_t seed = 1;
};

// The description of what is wrong with the settings, or nullopt.
std::optional<std::string> validate(const MazeGeneratorSettings& settings);

// Home `S` near the top-left corner, goal `G` near the bottom-right; every free cell is reachable
// from `S`, so every home reaches `G`. Throws std::invalid_argument for invalid settings or a maze
// with no room for the robots.
Maze generateMaze(const MazeGeneratorSettings& settings);

} // namespace coopdyna
