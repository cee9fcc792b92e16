// Section 4's result: with a second robot sharing what it finds, robot 1's first trip is shorter.
#include "TeamTestSupport.h"

#include <gtest/gtest.h>

using namespace coopdyna;
using namespace coopdyna::testing;

namespace {

// Mean over runs of robot 1's first forward leg (home to goal).
double firstTrip(const Maze& maze, ExperimentMode mode, int runs) {
    ExperimentConfig c;
    c.mode = mode;
    c.robots = mode == ExperimentMode::Cooperative ? 2 : 1;
    c.trials = 1;
    double sum = 0;
    for (int run = 1; run <= runs; ++run)
        sum += runLegs(maze, c, run).front().steps;
    return sum / runs;
}

} // namespace

TEST(CooperationSpeedup, FirstTripIsShorterWithATeam) {
    // First trips are random walks with a spread as large as their mean: 40 runs each.
    const Maze maze = mazeFile("dyna-maze.maze");
    const double alone = firstTrip(maze, ExperimentMode::Symmetric, 40);
    const double team = firstTrip(maze, ExperimentMode::Cooperative, 40);
    EXPECT_LT(team, 0.8 * alone) << "alone " << alone << ", cooperative " << team;
}
