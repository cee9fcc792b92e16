#include "experiment/GridExecutor.h"
#include "experiment/TrialStatistics.h"
#include "grid/MazeFormat.h"
#include "grid/MazeGenerator.h"
#include "learning/PriorityQueue.h"

#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace coopdyna;

namespace {

Maze dynaMaze() {
    std::ifstream in(COOPDYNA_MAZE_DIR "/dyna-maze.maze");
    std::stringstream s;
    s << in.rdbuf();
    return parseMaze(s.str(), "dyna-maze.maze");
}

// Total real steps and the last trial's mean, over `runs` runs of classic Dyna.
std::pair<double, double> learn(const Maze& maze, DynaParameters params, int runs, int trials) {
    ExperimentConfig c;
    c.mode = ExperimentMode::Dyna;
    c.robots = 1;
    c.trials = trials;
    c.params = params;
    long total = 0;
    TrialStatistics stats;
    for (int run = 1; run <= runs; ++run) {
        GridExecutor ex(maze, c, run);
        ex.onLegEnded = [&](const LegRecord& l) {
            total += l.steps;
            stats.add(l);
        };
        ex.runToEnd();
    }
    return {static_cast<double>(total) / runs, stats.summary(1, trials).meanSteps};
}

} // namespace

TEST(SweepQueue, PopsTheHighestPriorityAndDropsSupersededEntries) {
    SweepQueue q(10);
    q.push(3, 0.5f);
    q.push(7, 0.9f);
    q.push(3, 1.5f); // raises 3 above 7
    q.push(7, 0.1f); // lower than queued: ignored
    int x = -1;
    ASSERT_TRUE(q.pop(x));
    EXPECT_EQ(x, 3);
    ASSERT_TRUE(q.pop(x));
    EXPECT_EQ(x, 7);
    EXPECT_FALSE(q.pop(x)); // the stale (3, 0.5) entry is not returned
}

TEST(Planners, DynaQLearnsTheDynaMazeWithTheTextbookSettings) {
    DynaParameters p;
    p.planner = PlannerKind::DynaQ;
    p.alpha = 0.1;
    p.gamma = 0.95;
    p.stepCost = 0;
    const auto [total, last] = learn(dynaMaze(), p, 10, 8);
    EXPECT_LT(last, 14 * 1.5); // epsilon 0.1 keeps it a little above the shortest path
    EXPECT_GT(total, 8 * 14);
}

TEST(Planners, PrioritizedSweepingNeedsFewerRealSteps) {
    MazeGeneratorSettings s;
    s.kind = MazeKind::Rooms;
    s.rows = 20;
    s.cols = 20;
    const Maze maze = generateMaze(s);
    DynaParameters uniform;
    DynaParameters prioritized;
    prioritized.planner = PlannerKind::Prioritized;
    const double u = learn(maze, uniform, 12, 6).first;
    const double p = learn(maze, prioritized, 12, 6).first;
    EXPECT_LT(p, 0.9 * u) << "uniform " << u << " prioritized " << p;
}

TEST(Planners, EveryPlannerWorksSymmetricallyAndInATeam) {
    for (PlannerKind kind : {PlannerKind::DynaPi, PlannerKind::DynaQ, PlannerKind::Prioritized}) {
        ExperimentConfig c;
        c.params.planner = kind;
        c.trials = 3;
        int legs = 0;
        GridExecutor ex(dynaMaze(), c, 1);
        ex.onLegEnded = [&](const LegRecord& l) {
            ++legs;
            EXPECT_FALSE(l.capped) << plannerName(kind);
        };
        ex.runToEnd();
        EXPECT_EQ(legs, 2 * 2 * 3) << plannerName(kind); // 2 robots, 3 trials of 2 legs
    }
}
