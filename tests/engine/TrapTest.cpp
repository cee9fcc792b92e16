// No robot may be trapped: a policy loop over cells whose evaluation is zero is left in bounded
// time.
#include "learning/DynaAgent.h"

#include <gtest/gtest.h>

using namespace coopdyna;

namespace {

// Steps until a robot whose policy sends it round a two-cell loop at full strength, with every way
// out at the bottom of the range, leaves the loop (or `limit` if it never does). The world is an
// open 3x4 room the robot has explored; the goal is known.
int stepsToLeaveLoop(const DynaParameters& params, std::uint64_t seed, int limit) {
    const GridShape shape(3, 4);
    DynaAgent agent(shape, {1, 1}, params, true);
    for (int i = 0; i < shape.cellCount(); ++i)
        agent.mutableModel().markFree(shape.cellAt(i));
    agent.receiveGoal({0, 3});
    const Cell a{1, 1}, b{1, 2};
    const float top = static_cast<float>(params.policyLimit);
    for (Cell c : {a, b})
        for (Action act : kAllActions)
            agent.mutablePolicy().set(c, act, -top);
    agent.mutablePolicy().set(a, Action::Right, top);
    agent.mutablePolicy().set(b, Action::Left, top);
    Random rng(seed);
    for (int step = 1; step <= limit; ++step) {
        const Action act = agent.chooseAction(rng);
        const Cell to = neighbour(agent.position(), act);
        const bool inside = shape.contains(to);
        agent.realStep(act, inside ? StepOutcome::Moved : StepOutcome::BlockedByObstacle,
                       to == Cell{0, 3}, true, rng);
        if (!(agent.position() == a) && !(agent.position() == b)) return step;
    }
    return limit;
}

} // namespace

TEST(Traps, TwoCellLoopIsLeftWithTheDefaultSettings) {
    const DynaParameters defaults;
    int worst = 0;
    for (std::uint64_t seed = 1; seed <= 30; ++seed)
        worst = std::max(worst, stepsToLeaveLoop(defaults, seed, 100000));
    EXPECT_LT(worst, 400) << "the revisit rule must break the loop within a few hundred steps";
}

TEST(Traps, WithoutTheRevisitRuleTheLoopHoldsFarLonger) {
    // The same situation with the rule off: the step cost alone drains the loop only slowly (the
    // loop's values settle near -c / (1 - gamma), where the TD error vanishes), and without
    // planning it does not drain at all.
    DynaParameters literal;
    literal.revisitScale = 0;
    long total = 0;
    for (std::uint64_t seed = 1; seed <= 10; ++seed)
        total += stepsToLeaveLoop(literal, seed, 20000);
    EXPECT_GT(total / 10, 1000);
    literal.planningSteps = 0;
    EXPECT_EQ(stepsToLeaveLoop(literal, 1, 5000), 5000);
}

#include "experiment/GridExecutor.h"
#include "experiment/TrialStatistics.h"
#include "grid/MazeGenerator.h"

namespace {

double lastTrialSteps(const Maze& maze, bool keepDeadEnds, int runs) {
    ExperimentConfig c;
    c.mode = ExperimentMode::Symmetric;
    c.robots = 1;
    c.maxSteps = 20000;
    c.params.keepDeadEnds = keepDeadEnds;
    TrialStatistics stats;
    for (int run = 1; run <= runs; ++run) {
        GridExecutor ex(maze, c, run);
        ex.onLegEnded = [&](const LegRecord& l) { stats.add(l); };
        ex.runToEnd();
    }
    return stats.summary(1, c.trials).meanSteps;
}

} // namespace

TEST(Traps, DeadEndsDoNotTrapTheWayBackInAPerfectMaze) {
    // In a tree every side branch is a dead end; the paper's transformation turns each "leave the
    // branch" into "enter it" for the way back.
    MazeGeneratorSettings s;
    s.kind = MazeKind::Perfect;
    s.rows = 11;
    s.cols = 11;
    s.seed = 4;
    const Maze maze = generateMaze(s);
    const int shortest = *shortestPathLength(maze, *maze.markedHome(1), maze.goal());
    const double kept = lastTrialSteps(maze, true, 10);
    const double literal = lastTrialSteps(maze, false, 10);
    EXPECT_LT(kept, 2.0 * shortest) << "shortest " << shortest;
    EXPECT_GT(literal, 5 * kept);
}
