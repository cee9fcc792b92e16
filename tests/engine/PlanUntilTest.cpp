// DynaAgent::planUntil (the rig's `--planning auto`): at least the minimum, at most the maximum,
// and no more once the stop flag is set.
#include "experiment/GridExecutor.h"
#include "grid/MazeFormat.h"

#include <atomic>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <thread>

using namespace coopdyna;

namespace {

// A robot that has walked the Dyna maze for a while: a map and tables worth planning over.
RobotRun walkedRobot(PlannerKind planner) {
    std::ifstream in(COOPDYNA_MAZE_DIR "/dyna-maze.maze");
    std::stringstream text;
    text << in.rdbuf();
    const Maze maze = parseMaze(text.str(), "dyna-maze.maze");
    ExperimentConfig c;
    c.mode = ExperimentMode::Symmetric;
    c.robots = 1;
    c.trials = 3;
    c.params.planner = planner;
    c.params.planningSteps = 5;
    GridExecutor executor(maze, c, 1);
    for (int t = 0; t < 60; ++t)
        executor.tick();
    return executor.robots()[0];
}

bool sameTables(const DynaAgent& a, const DynaAgent& b) {
    for (int x = 0; x < a.policy().shape().cellCount(); ++x)
        if (a.policy().row(x) != b.policy().row(x)) return false;
    return a.evaluation(Leg::Forward) == b.evaluation(Leg::Forward) &&
           a.evaluation(Leg::Back) == b.evaluation(Leg::Back);
}

} // namespace

// With the stop flag already set (a decision due the moment planning begins) the agent makes the
// minimum, and those are exactly plan()'s steps: the fixed-K path and the auto path agree.
TEST(PlanUntil, WithTheStopSetItMakesExactlyTheMinimumAndTheyArePlansSteps) {
    for (PlannerKind planner : {PlannerKind::DynaPi, PlannerKind::Prioritized}) {
        RobotRun fixed = walkedRobot(planner);
        RobotRun automatic = fixed;
        const long before = automatic.agent.plannedSteps();
        fixed.agent.plan(fixed.rng, 100);
        const std::atomic<bool> stop{true};
        EXPECT_EQ(automatic.agent.planUntil(automatic.rng, stop, 100, 1000000), 100);
        EXPECT_EQ(automatic.agent.plannedSteps() - before, 100);
        EXPECT_TRUE(sameTables(fixed.agent, automatic.agent)) << plannerName(planner);
        EXPECT_EQ(fixed.rng.bits(), automatic.rng.bits()) << plannerName(planner);
    }
}

// Never stopped, it makes the maximum and no more; the maximum wins over a larger minimum.
TEST(PlanUntil, WithoutAStopItMakesTheMaximum) {
    RobotRun robot = walkedRobot(PlannerKind::DynaPi);
    const std::atomic<bool> never{false};
    EXPECT_EQ(robot.agent.planUntil(robot.rng, never, 10, 5000), 5000);
    EXPECT_EQ(robot.agent.planUntil(robot.rng, never, 300, 200), 200);
    EXPECT_EQ(robot.agent.planUntil(robot.rng, never, 0, 0), 0);
}

// The decision comes due while the agent plans on another thread with no useful maximum: it
// returns (the test would hang otherwise), having made at least the minimum, in whole chunks.
TEST(PlanUntil, SettingTheStopFlagEndsPlanningOnAnotherThread) {
    RobotRun robot = walkedRobot(PlannerKind::DynaPi);
    std::atomic<bool> stop{false};
    std::atomic<bool> begun{false};
    long done = -1;
    const long huge = 1L << 60;
    std::thread planner([&] {
        begun.store(true);
        done = robot.agent.planUntil(robot.rng, stop, 1000, huge);
    });
    while (!begun.load())
        std::this_thread::yield();
    stop.store(true);
    planner.join();
    EXPECT_GE(done, 1000);
    EXPECT_LT(done, huge);
    EXPECT_EQ((done - 1000) % DynaAgent::kStopCheckSteps, 0);
}
