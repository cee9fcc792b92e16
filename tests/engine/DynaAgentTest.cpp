#include "learning/DynaAgent.h"

#include "grid/MazeFormat.h"

#include <gtest/gtest.h>

using namespace coopdyna;

namespace {

DynaParameters noPlanning() {
    DynaParameters p;
    p.planningSteps = 0;
    return p;
}

} // namespace

TEST(DynaAgent, OneTemporalDifferenceUpdateByHand) {
    // A corridor S . G: home (0,0), goal (0,2).
    DynaAgent agent(GridShape(1, 3), {0, 0}, noPlanning(), true);
    agent.mutableEvaluation(Leg::Forward)[1] = 0.5f;
    Random rng(1);
    agent.realStep(Action::Right, StepOutcome::Moved, false, true, rng);
    // delta = r + gamma V(y) - V(x) = -0.01 + 0.9 * 0.5 - 0 = 0.44
    EXPECT_NEAR(agent.evaluation(Leg::Forward)[0], 0.1 * 0.44, 1e-6);
    EXPECT_NEAR(agent.policy().value(Cell{0, 0}, Action::Right), 4 * 0.44, 1e-5);
    EXPECT_EQ(agent.position(), (Cell{0, 1}));
    EXPECT_FALSE(agent.model().goal());
    // Entering the target: r = 1 and the target's value counts as 0: delta = 1 - 0.5.
    const RealStepReport r = agent.realStep(Action::Right, StepOutcome::Moved, true, true, rng);
    EXPECT_TRUE(r.legEnded);
    EXPECT_EQ(r.discoveredGoal, (Cell{0, 2}));
    EXPECT_NEAR(agent.evaluation(Leg::Forward)[1], 0.5 + 0.1 * 0.5, 1e-6);
    // The goal turns the robot round (section 2.2): back leg, second evaluation, transformed
    // policy: w'[(0,2)][left] = w[(0,1)][right].
    EXPECT_EQ(agent.leg(), Leg::Back);
    EXPECT_EQ(agent.target(), (Cell{0, 0}));
    EXPECT_NEAR(agent.policy().value(Cell{0, 2}, Action::Left), 4 * 0.5, 1e-5);
    EXPECT_NEAR(agent.policy().value(Cell{0, 1}, Action::Left), 4 * 0.44, 1e-5);
}

TEST(DynaAgent, BlockedStepRecordsTheObstacleAndCostsAStep) {
    for (double cost : {0.0, 0.01, 0.05}) {
        DynaParameters p = noPlanning();
        p.stepCost = cost;
        DynaAgent agent(GridShape(2, 2), {0, 0}, p, true);
        Random rng(1);
        const RealStepReport r =
            agent.realStep(Action::Down, StepOutcome::BlockedByObstacle, false, true, rng);
        EXPECT_EQ(r.discoveredObstacle, (Cell{1, 0}));
        EXPECT_EQ(agent.model().knowledge(Cell{1, 0}), CellKnowledge::Obstacle);
        EXPECT_EQ(agent.position(), (Cell{0, 0}));
        // delta = -cost + gamma V(x) - V(x) with V = 0
        EXPECT_NEAR(agent.policy().value(Cell{0, 0}, Action::Down), -4 * cost, 1e-6);
        EXPECT_NEAR(agent.evaluation(Leg::Forward)[0], -0.1 * cost, 1e-7);
        // The arena's edge is sensed too, but is no cell of the map.
        const RealStepReport edge =
            agent.realStep(Action::Up, StepOutcome::BlockedByObstacle, false, true, rng);
        EXPECT_FALSE(edge.discoveredObstacle);
    }
}

// On the rig a robot that has finished parks in a cell the others know free (docs/rig.md,
// "Parking"): a step blocked there makes the cell an obstacle of the map (not a step into a wall
// that the map says is open, which planning would undo at once), no hypothetical step starts there
// any more, and a received policy value naming that cell does not open it again.
TEST(DynaAgent, AStepBlockedByACellKnownFreeMakesItAnObstacleThatAMessageDoesNotReopen) {
    DynaParameters p = noPlanning();
    ASSERT_TRUE(p.markFreeOnReceipt);
    DynaAgent agent(GridShape(1, 3), {0, 0}, p, true);
    Random rng(1);
    agent.realStep(Action::Right, StepOutcome::Moved, false, true, rng); // (0,1) is free
    agent.realStep(Action::Left, StepOutcome::Moved, false, true, rng);  // back home
    ASSERT_EQ(agent.model().knowledge(Cell{0, 1}), CellKnowledge::Free);
    ASSERT_EQ(agent.model().knownFree().size(), 2u);
    const RealStepReport r =
        agent.realStep(Action::Right, StepOutcome::BlockedByObstacle, false, true, rng);
    EXPECT_EQ(r.discoveredObstacle, (Cell{0, 1})); // news for the team as well
    EXPECT_EQ(agent.model().knowledge(Cell{0, 1}), CellKnowledge::Obstacle);
    EXPECT_EQ(agent.model().knownFree(), std::vector<int>{0});
    agent.receivePolicyValue({{Cell{0, 1}, Action::Right}, 0.5f});
    EXPECT_EQ(agent.model().knowledge(Cell{0, 1}), CellKnowledge::Obstacle);
    // An unknown cell named by a message still becomes free (the sender stood there).
    agent.receivePolicyValue({{Cell{0, 2}, Action::Left}, 0.5f});
    EXPECT_EQ(agent.model().knowledge(Cell{0, 2}), CellKnowledge::Free);
    // A team-mate's report of the blocked cell does the same for a robot that knew it free.
    DynaAgent other(GridShape(1, 3), {0, 0}, p, true);
    other.realStep(Action::Right, StepOutcome::Moved, false, true, rng);
    other.receiveObstacle(Cell{0, 2});
    EXPECT_EQ(other.model().knowledge(Cell{0, 2}), CellKnowledge::Obstacle);
    other.receiveObstacle(Cell{0, 1}); // it stands there: the cell under a robot stays free
    EXPECT_EQ(other.model().knowledge(Cell{0, 1}), CellKnowledge::Free);
    other.realStep(Action::Left, StepOutcome::Moved, false, true, rng);
    other.receiveObstacle(Cell{0, 1});
    EXPECT_EQ(other.model().knowledge(Cell{0, 1}), CellKnowledge::Obstacle);
}

TEST(WorldModel, ABlockedCellKnownFreeBecomesAnObstacleExceptHomeAndGoal) {
    WorldModel m(GridShape(2, 2), {0, 0});
    m.markFree({0, 1});
    m.markFree({1, 1});
    m.markGoal({1, 1});
    const auto revision = m.revision();
    EXPECT_FALSE(m.markBlocked({0, 0})); // home
    EXPECT_FALSE(m.markBlocked({1, 1})); // goal
    EXPECT_EQ(m.revision(), revision);
    EXPECT_TRUE(m.markBlocked({0, 1}));
    EXPECT_FALSE(m.markBlocked({0, 1})); // no news the second time
    EXPECT_TRUE(m.markBlocked({1, 0}));  // unknown: as markObstacle
    EXPECT_TRUE(m.blocks({0, 1}));
    EXPECT_TRUE(m.blocks({1, 0}));
    EXPECT_EQ(m.knownFree(), (std::vector<int>{0, 3}));
    EXPECT_GT(m.revision(), revision);
}

// The dead ends are cached against obstacleRevision(): it moves with every new obstacle (a blocked
// free cell included) and the goal, and not with a newly known free cell.
TEST(WorldModel, TheObstacleRevisionMovesWithObstaclesAndTheGoalOnly) {
    WorldModel m(GridShape(3, 3), {0, 0});
    auto r = m.obstacleRevision();
    EXPECT_TRUE(m.markFree({0, 1}));
    EXPECT_EQ(m.obstacleRevision(), r);
    EXPECT_TRUE(m.markObstacle({1, 1}));
    EXPECT_GT(m.obstacleRevision(), r);
    r = m.obstacleRevision();
    EXPECT_TRUE(m.markGoal({2, 2}));
    EXPECT_GT(m.obstacleRevision(), r);
    r = m.obstacleRevision();
    EXPECT_TRUE(m.markBlocked({0, 1})); // known free, now blocked
    EXPECT_GT(m.obstacleRevision(), r);
}

TEST(DynaAgent, ForcedMovesDoNotLearn) {
    DynaAgent agent(GridShape(1, 3), {0, 0}, noPlanning(), true);
    Random rng(1);
    const RealStepReport r = agent.realStep(Action::Right, StepOutcome::Moved, false, false, rng);
    EXPECT_FALSE(r.shared);
    EXPECT_EQ(agent.policy().value(Cell{0, 0}, Action::Right), 0.0f);
    EXPECT_EQ(agent.evaluation(Leg::Forward)[0], 0.0f);
    EXPECT_EQ(agent.model().knowledge(Cell{0, 1}), CellKnowledge::Free); // the map still learns
}

TEST(DynaAgent, PlanningPropagatesTheGoalThroughTheModel) {
    // Once the goal is known, hypothetical steps alone raise the values along the corridor.
    DynaParameters p;
    p.planningSteps = 0;
    DynaAgent agent(GridShape(1, 5), {0, 0}, p, true);
    Random rng(3);
    for (int c = 1; c <= 3; ++c)
        agent.mutableModel().markFree({0, c});
    agent.receiveGoal({0, 4});
    agent.plan(rng, 20000);
    const auto& v = agent.evaluation(Leg::Forward);
    EXPECT_GT(v[3], v[2]);
    EXPECT_GT(v[2], v[1]);
    EXPECT_GT(v[1], v[0]);
    EXPECT_EQ(agent.policy().arrow(3), Action::Right);
    EXPECT_EQ(agent.policy().arrow(0), Action::Right);
}

TEST(DynaAgent, SameSeedSameLearning) {
    auto run = [](std::uint64_t seed) {
        DynaAgent agent(GridShape(4, 4), {0, 0}, DynaParameters{}, true);
        agent.receiveGoal({3, 3});
        Random rng(seed);
        for (int i = 0; i < 50; ++i) {
            const Action a = agent.chooseAction(rng);
            const Cell to = neighbour(agent.position(), a);
            const bool inside = GridShape(4, 4).contains(to);
            agent.realStep(a, inside ? StepOutcome::Moved : StepOutcome::BlockedByObstacle,
                           to == Cell{3, 3}, true, rng);
        }
        return agent.policy();
    };
    EXPECT_EQ(run(7), run(7));
    EXPECT_NE(run(7), run(8));
}

TEST(DynaAgent, RevisitRuleRaisesTheTemperatureOnlyAfterRepeatedDecisions) {
    DynaAgent agent(GridShape(1, 3), {0, 0}, noPlanning(), true);
    Random rng(1);
    EXPECT_FLOAT_EQ(agent.decisionTemperature(), 1.0f);
    for (int i = 0; i < 12; ++i)
        agent.realStep(Action::Left, StepOutcome::BlockedByObstacle, false, true, rng);
    EXPECT_EQ(agent.decisionsHere({0, 0}), 12);
    EXPECT_FLOAT_EQ(agent.decisionTemperature(), 3.0f); // 12 / revisitScale 4
}

TEST(DynaAgent, ValuesReceivedOnABackLegAreFoldedExactly) {
    // Three values for one entry while on the back leg: at the turn they must have the effect of
    // three averagings in a row, however they are stored.
    DynaAgent agent(GridShape(1, 3), {0, 0}, noPlanning(), true);
    agent.receiveGoal({0, 2});
    agent.setLeg(Leg::Back);
    agent.setPosition({0, 1});
    const float v[3] = {6.0f, -2.0f, 3.5f};
    for (float value : v)
        agent.receivePolicyValue({{Cell{0, 2}, Action::Left}, value});
    agent.receivePolicyValue({{Cell{0, 1}, Action::Right}, 1.0f});
    EXPECT_EQ(agent.pendingPolicyValues(), 4u);
    EXPECT_EQ(agent.pendingValues().size(), 2u); // bounded by the entries, not the messages
    Random rng(1);
    agent.realStep(Action::Left, StepOutcome::Moved, false, true, rng); // home: turn round
    ASSERT_EQ(agent.leg(), Leg::Forward);
    // The transformed value of (0,2) left before the averagings was w[(0,1)][right] = 0.
    float expected = 0.0f;
    for (float value : v)
        expected = (expected + value) / 2;
    EXPECT_FLOAT_EQ(agent.policy().value(Cell{0, 2}, Action::Left), expected);
    EXPECT_EQ(agent.pendingPolicyValues(), 0u);
}
