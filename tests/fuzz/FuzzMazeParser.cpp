// libFuzzer target: the .maze parser either returns a maze that obeys every rule or throws
// MazeFormatError; any other exception, a crash or a sanitizer report is a finding.
#include "grid/MazeFormat.h"

#include <cstdint>
#include <cstdlib>
#include <string_view>

using namespace coopdyna;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        const Maze maze = parseMaze(text, "fuzz.maze");
        if (!shortestPathLength(maze, *maze.markedHome(1), maze.goal())) std::abort();
        if (!(parseMaze(formatMaze(maze), "again") == maze)) std::abort();
    } catch (const MazeFormatError& e) {
        if (e.line() < 1 || e.column() < 1) std::abort();
    }
    return 0;
}
