// A sweep: the cross product of mazes, modes, robot counts, planners, parameters and runs, read
// from a JSON file and expanded into independent jobs (`coopdyna-cli sweep`).
#pragma once

#include "experiment/ExperimentConfig.h"
#include "grid/Maze.h"

#include <QString>
#include <string>
#include <vector>

namespace coopdyna::cli {

struct SweepMaze {
    std::string label; // file path, or the generator's description
    Maze maze;
};

struct SweepJob {
    int id = 0; // position in the expansion order (0-based)
    int mazeIndex = 0;
    ExperimentConfig config; // runs == 1; `run` below is the run index passed to the executor
    int run = 1;
    std::string variant; // the labels of its variants (docs/sweeps.md), "" without variants
};

struct SweepPlan {
    std::vector<SweepMaze> mazes;
    std::vector<SweepJob> jobs;
    QByteArray fingerprint; // hash of the expanded plan: a resumed sweep must have the same one
};

// Reads and expands `path`. Throws BadInput naming the file and the problem.
SweepPlan loadSweepPlan(const QString& path);

// The CSV header and one job's row prefix (every parameter as a column).
std::string sweepCsvHeader();
std::string sweepRowPrefix(const SweepPlan& plan, const SweepJob& job);

} // namespace coopdyna::cli
