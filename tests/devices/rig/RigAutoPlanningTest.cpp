// `--planning auto` on the simulated rig: the planning thread fills the time between decisions,
// each decision has at least K hypothetical steps and at most the cap, and planning never holds a
// decision up.
#include "files/MazeFile.h"
#include "rig/RigTrialSupervisor.h"
#include "rig/SimulatedRig.h"

#include <gtest/gtest.h>
#include <numeric>
#include <thread>

using namespace coopdyna;
using namespace coopdyna::rig;

namespace {

Maze autoPlanningMaze(const char* name) {
    const MazeLoad load = loadMazeFile(QString(COOPDYNA_MAZE_DIR) + "/" + name);
    if (!load.maze) throw std::runtime_error(load.error);
    return *load.maze;
}

ExperimentConfig autoPlanningConfig(int robots, int trials, int k, long cap) {
    ExperimentConfig c;
    c.mode = robots > 1 ? ExperimentMode::Cooperative : ExperimentMode::Symmetric;
    c.robots = robots;
    c.trials = trials;
    c.params.planningSteps = k;
    c.planning = PlanningMode::Auto;
    c.planningCap = cap;
    c.seed = 3;
    return c;
}

// The simulated rig's closed loop, one control cycle at each pose update (as SimulatedRigLoop),
// with what the app does after a cycle: a snapshot's read of every agent's tables, then
// resumePlanning(). `waitForCap`: before the next cycle the test waits until the planning thread
// has stopped by itself (every robot has reached the cap): a rig with time to spare. Otherwise
// the cycles follow each other at once (the planning thread gets whatever time is left).
struct AutoLoopResult {
    bool finished = false;
    std::vector<int> realSteps; // per robot, over its legs
    long evaluationsRead = 0;   // values read that planning had set
};

AutoLoopResult runAutoLoop(const Maze& maze, RigTrialSupervisor& supervisor, bool waitForCap,
                           double maxSeconds = 3600) {
    SimulatedRig rig(maze, supervisor.homes(), {});
    AutoLoopResult result;
    result.realSteps.assign(supervisor.homes().size(), 0);
    supervisor.onLegEnded = [&](const LegRecord& l) {
        result.realSteps[static_cast<std::size_t>(l.robot - 1)] += l.steps;
    };
    const double period = 1.0 / rig.settings().trackingRate;
    double nextControl = rig.time();
    while (!supervisor.finished() && rig.time() < maxSeconds) {
        if (rig.time() + 1e-9 >= nextControl) {
            nextControl += period;
            if (waitForCap)
                while (supervisor.planningNow())
                    std::this_thread::yield();
            rig.setCommands(
                supervisor.update(rig.time(), rig.poseSource().poses(rig.time()), rig.linkUp()));
            for (const RobotRun& robot : supervisor.robots()) // a snapshot: the thread is stopped
                for (float v : robot.agent.evaluation(robot.agent.leg()))
                    result.evaluationsRead += v != 0.0f ? 1 : 0; // reads what planning writes
            supervisor.resumePlanning();
        }
        rig.step();
    }
    result.finished = supervisor.finished();
    return result;
}

} // namespace

// Cycles back to back, a cap far beyond what a cycle's gap allows: the run ends (a planning that
// did not stop when a decision came due would hold update() for 10^9 steps), every real step of
// every robot had at least K = 40 hypothetical steps, and one count per real step was kept.
TEST(RigAutoPlanning, EveryDecisionHasAtLeastKStepsAndPlanningStopsWhenItIsDue) {
    const Maze maze = autoPlanningMaze("paper-two-robots.maze");
    RigTrialSupervisor supervisor(maze, autoPlanningConfig(2, 1, 40, 1000000000L), {}, 1);
    ASSERT_TRUE(supervisor.autoPlanning());
    const AutoLoopResult result = runAutoLoop(maze, supervisor, false);
    ASSERT_TRUE(result.finished);
    EXPECT_GT(result.evaluationsRead, 0);
    const DecisionTiming& timing = supervisor.decisionTiming();
    ASSERT_EQ(timing.stepsPerDecision.size(), 2u);
    for (std::size_t r = 0; r < 2; ++r) {
        const auto& steps = timing.stepsPerDecision[r];
        EXPECT_EQ(static_cast<int>(steps.size()), result.realSteps[r]) << "robot " << r + 1;
        for (long n : steps)
            ASSERT_GE(n, 40) << "robot " << r + 1;
        EXPECT_GT(supervisor.planningRate(static_cast<int>(r)), 0);
    }
    EXPECT_EQ(timing.dueToIssued.size(), timing.work.size());
    EXPECT_GT(timing.dueToIssued.size(), 10u);
}

// With time to spare between the cycles each robot plans exactly the cap for each decision, on
// the planning thread (the top-up to K never runs).
TEST(RigAutoPlanning, WithTimeToSpareEachRobotPlansTheCapPerDecision) {
    const Maze maze = autoPlanningMaze("paper-two-robots.maze");
    RigTrialSupervisor supervisor(maze, autoPlanningConfig(2, 1, 100, 3000), {}, 1);
    const AutoLoopResult result = runAutoLoop(maze, supervisor, true);
    ASSERT_TRUE(result.finished);
    for (std::size_t r = 0; r < 2; ++r) {
        const auto& steps = supervisor.decisionTiming().stepsPerDecision[r];
        ASSERT_EQ(static_cast<int>(steps.size()), result.realSteps[r]);
        for (long n : steps)
            ASSERT_EQ(n, 3000) << "robot " << r + 1;
    }
}

// An auto run learns: one robot with K = 0 (auto plans up to the cap between decisions) needs
// fewer real steps over its trials than the same seed without planning.
TEST(RigAutoPlanning, AnAutoRunNeedsFewerStepsThanNoPlanningOnTheSameSeed) {
    const Maze maze = autoPlanningMaze("paper-two-robots.maze");
    ExperimentConfig none = autoPlanningConfig(1, 3, 0, 1);
    none.planning = PlanningMode::Fixed;
    RigTrialSupervisor without(maze, none, {}, 1);
    RigTrialSupervisor with(maze, autoPlanningConfig(1, 3, 0, 2000), {}, 1);
    ASSERT_FALSE(without.autoPlanning());
    const AutoLoopResult a = runAutoLoop(maze, without, false, 36000);
    const AutoLoopResult b = runAutoLoop(maze, with, true, 36000);
    ASSERT_TRUE(a.finished);
    ASSERT_TRUE(b.finished);
    EXPECT_LT(b.realSteps[0], a.realSteps[0]);
    EXPECT_LT(b.realSteps[0] * 2, a.realSteps[0])
        << "auto " << b.realSteps[0] << ", K = 0 " << a.realSteps[0];
}
