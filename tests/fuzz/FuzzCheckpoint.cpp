// libFuzzer target: restoring a checkpoint either succeeds (and then writes back to the same text
// it would restore again) or throws CheckpointError; anything else is a finding.
#include "experiment/Checkpoint.h"
#include "grid/MazeFormat.h"

#include <cstdlib>

using namespace coopdyna;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const Maze maze = parseMaze("S.#\n..G\n", "fuzz");
    ExperimentConfig config;
    config.robots = 2;
    GridExecutor executor(maze, config, 1);
    const std::string before = writeCheckpoint(executor);
    try {
        restoreCheckpoint(executor, std::string_view(reinterpret_cast<const char*>(data), size),
                          "fuzz");
    } catch (const CheckpointError&) {
        if (writeCheckpoint(executor) != before)
            std::abort(); // a refused checkpoint changes nothing
        return 0;
    }
    const std::string again = writeCheckpoint(executor);
    GridExecutor other(maze, config, 1);
    restoreCheckpoint(other, again, "again");
    if (writeCheckpoint(other) != again) std::abort();
    for (int i = 0; i < 3 && !executor.finished(); ++i)
        executor.tick(); // a restored run can go on
    return 0;
}
