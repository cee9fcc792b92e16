// The orientation rule of cooperation (docs/team-rules.md): only goal-directed values are shared,
// and a back-leg receiver keeps them until it turns round. Here is the two-cell loop it prevents.
#include "TeamTestSupport.h"
#include "team/TeamChannel.h"

#include <gtest/gtest.h>

using namespace coopdyna;
using namespace coopdyna::testing;

namespace {

// Row 0 is a corridor from the receiver's home (0,0) to the goal (0,5); below (0,3) lies a pocket,
// (1,3): the sender's home.
const char* kMaze = "S....G\n###2##\n";
constexpr Cell kJunction{0, 3}; // c1
constexpr Cell kPocket{1, 3};   // c2: the other robot's home

// The paper's literal reward and no revisit rule: nothing but the TD error can correct a loop.
DynaParameters literal() {
    DynaParameters p;
    p.stepCost = 0.0;
    p.revisitScale = 0.0;
    p.planningSteps = 0;
    return p;
}

// The receiver early on its first back leg: its evaluation is still zero; its own values lead
// home along the corridor and out of the pocket; at the junction it has learned nothing yet.
DynaAgent receiverOnItsWayHome(const Maze& maze) {
    DynaAgent r(maze.shape(), Cell{0, 0}, literal(), true);
    r.mutableModel().markGoal(maze.goal());
    r.setLeg(Leg::Back);
    r.setPosition(Cell{0, 4});
    for (int col = 1; col < maze.cols(); ++col)
        if (col != kJunction.col) r.mutablePolicy().set(Cell{0, col}, Action::Left, 3.0f);
    r.mutablePolicy().set(kPocket, Action::Up, 8.0f);
    return r;
}

// What the other robot shares as it enters its home in the pocket from the junction, on its back
// leg: its step is home-directed, (c1, down).
RealStepReport senderEntersItsHome(const Maze& maze) {
    DynaAgent sender(maze.shape(), kPocket, literal(), true);
    sender.mutableModel().markGoal(maze.goal());
    sender.setLeg(Leg::Back);
    sender.setPosition(kJunction);
    sender.mutablePolicy().set(kJunction, Action::Down, 8.0f);
    Random rng(1);
    return sender.realStep(Action::Down, StepOutcome::Moved, false, true, rng);
}

struct Walk {
    int steps = 0;
    int inLoop = 0; // steps taken on the junction or in the pocket
    bool home = false;
};

Walk walkHome(DynaAgent& robot, const Maze& maze, int maxSteps, std::uint64_t seed) {
    Random rng(seed);
    Walk w;
    while (w.steps < maxSteps && !w.home) {
        const Action a = robot.chooseAction(rng);
        const Cell ahead = neighbour(robot.position(), a);
        const StepOutcome outcome =
            maze.isObstacle(ahead) ? StepOutcome::BlockedByObstacle : StepOutcome::Moved;
        ++w.steps;
        w.home = robot
                     .realStep(a, outcome, outcome == StepOutcome::Moved && ahead == maze.goal(),
                               true, rng)
                     .legEnded;
        if (robot.position() == kJunction || robot.position() == kPocket) ++w.inLoop;
    }
    return w;
}

} // namespace

TEST(TeamOrientation, SenderTurnsItsBackLegValueGoalDirected) {
    const RealStepReport sent = senderEntersItsHome(mazeText(kMaze));
    ASSERT_TRUE(sent.legEnded);
    ASSERT_TRUE(sent.shared);
    // (c1, down) towards its home is (c2, up) towards the goal: leave the pocket.
    EXPECT_EQ(sent.shared->entry, (PolicyEntry{kPocket, Action::Up}));
    EXPECT_GT(sent.shared->value, 0.0f);
}

TEST(TeamOrientation, AveragingHomeDirectedValuesIntoABackLegMakesTheReceiverCircle) {
    const Maze maze = mazeText(kMaze);
    const RealStepReport sent = senderEntersItsHome(maze);
    int reachedHome = 0;
    long steps = 0, inLoop = 0;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        DynaAgent naive = receiverOnItsWayHome(maze);
        // The naive reading: the raw home-directed entry, averaged in at once, every time the
        // other robot comes home.
        const PolicyEntry raw{kJunction, Action::Down};
        for (int legs = 0; legs < 8; ++legs) {
            const float w = naive.policy().value(raw.cell, raw.action);
            naive.mutablePolicy().set(raw.cell, raw.action, (w + sent.shared->value) / 2);
        }
        const float pull = naive.policy().value(raw.cell, raw.action);
        const Walk w = walkHome(naive, maze, 300, seed);
        reachedHome += w.home;
        steps += w.steps;
        inLoop += w.inLoop;
        if (w.home) continue;
        // It goes down into the other robot's home, up again by its own values, down again, and
        // nothing corrects it: on that loop V is 0 and the TD error r + gamma V' - V is 0.
        EXPECT_FLOAT_EQ(naive.policy().value(raw.cell, raw.action), pull);
        EXPECT_FLOAT_EQ(naive.evaluation(Leg::Back)[maze.shape().indexOf(kJunction)], 0.0f);
        EXPECT_FLOAT_EQ(naive.evaluation(Leg::Back)[maze.shape().indexOf(kPocket)], 0.0f);
    }
    // Only a draw against a policy value of 8 (probability about 1/1000 per visit) breaks it.
    EXPECT_LE(reachedHome, 3);
    EXPECT_GT(inLoop, 0.9 * steps);
}

TEST(TeamOrientation, TheRuleKeepsTheReceiverOnItsWayHome) {
    const Maze maze = mazeText(kMaze);
    const RealStepReport sent = senderEntersItsHome(maze);
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        DynaAgent robot = receiverOnItsWayHome(maze);
        for (int legs = 0; legs < 8; ++legs)
            receive(robot, *sent.shared); // the rule: kept
        EXPECT_EQ(robot.pendingPolicyValues(), 8u);
        const Walk w = walkHome(robot, maze, 400, seed);
        EXPECT_TRUE(w.home) << "seed " << seed;
        EXPECT_LT(w.steps, 100) << "seed " << seed;
        // At home it turned round and took the goal-directed values in: leave the pocket upwards.
        EXPECT_EQ(robot.leg(), Leg::Forward);
        EXPECT_EQ(robot.pendingPolicyValues(), 0u);
        EXPECT_GT(robot.policy().value(kPocket, Action::Up), 0.0f);
    }
}
