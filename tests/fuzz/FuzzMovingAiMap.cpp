// libFuzzer target: the MovingAI .map parser either returns a maze whose home reaches its goal and
// that round-trips through the .maze format, or throws MapFormatError naming a line; any other
// exception, a crash or a sanitizer report is a finding.
#include "grid/MazeFormat.h"
#include "grid/MovingAiMap.h"

#include <cstdint>
#include <cstdlib>
#include <string_view>

using namespace coopdyna;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        const Maze maze = parseMovingAiMap(text, "fuzz.map", "fuzz");
        const auto home = maze.markedHome(1);
        if (!home || *home == maze.goal()) std::abort();
        if (!shortestPathLength(maze, *home, maze.goal())) std::abort();
        if (!(parseMaze(formatMaze(maze), "again") == maze)) std::abort();
    } catch (const MapFormatError& e) {
        if (e.line() < 1) std::abort();
    }
    return 0;
}
