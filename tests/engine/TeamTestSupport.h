// Helpers shared by the team tests: mazes from resources/mazes and runs of the grid executor.
#pragma once

#include "experiment/GridExecutor.h"
#include "grid/MazeFormat.h"

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace coopdyna::testing {

inline Maze mazeFile(const std::string& name) {
    std::ifstream in(std::string(COOPDYNA_MAZE_DIR "/") + name);
    std::stringstream s;
    s << in.rdbuf();
    return parseMaze(s.str(), name);
}

inline Maze mazeText(const std::string& text) {
    return parseMaze(text, "test.maze");
}

inline std::vector<LegRecord> runLegs(const Maze& maze, const ExperimentConfig& config,
                                      int run = 1) {
    GridExecutor ex(maze, config, run);
    std::vector<LegRecord> legs;
    ex.onLegEnded = [&](const LegRecord& l) { legs.push_back(l); };
    ex.runToEnd();
    return legs;
}

inline std::vector<LegRecord> legsOf(const std::vector<LegRecord>& legs, int robot) {
    std::vector<LegRecord> out;
    for (const LegRecord& l : legs)
        if (l.robot == robot) out.push_back(l);
    return out;
}

} // namespace coopdyna::testing
