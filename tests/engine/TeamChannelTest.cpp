// Cooperation (paper, section 2.3): sharing, averaging, the lossy and noisy channel.
#include "team/TeamChannel.h"

#include "TeamTestSupport.h"
#include "learning/SymmetricTransform.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace coopdyna;
using namespace coopdyna::testing;

namespace {

DynaParameters noPlanning() {
    DynaParameters p;
    p.planningSteps = 0;
    return p;
}

std::vector<float> sharedValues(std::uint64_t seed, double noise, int count) {
    LossyTeamChannel channel(2, 0.0, noise, seed);
    for (int i = 0; i < count; ++i)
        channel.broadcast({0, SharedPolicyValue{{Cell{0, i}, Action::Right}, 1.0f}});
    std::vector<float> out;
    for (const TeamPayload& p : channel.take(1))
        out.push_back(std::get<SharedPolicyValue>(p).value);
    return out;
}

} // namespace

TEST(TeamSharing, ForwardLegReceiverAveragesAtOnce) {
    DynaAgent agent(GridShape(3, 3), Cell{0, 0}, noPlanning(), true);
    agent.mutablePolicy().set(Cell{1, 1}, Action::Up, 2.0f);
    agent.receivePolicyValue({{Cell{1, 1}, Action::Up}, 6.0f});
    EXPECT_FLOAT_EQ(agent.policy().value(Cell{1, 1}, Action::Up), 4.0f); // (2 + 6) / 2
    agent.receivePolicyValue({{Cell{1, 1}, Action::Up}, 0.0f});
    EXPECT_FLOAT_EQ(agent.policy().value(Cell{1, 1}, Action::Up), 2.0f);
    EXPECT_EQ(agent.pendingPolicyValues(), 0u);
    // The sender stood there: the receiver may plan from that cell now.
    EXPECT_EQ(agent.model().knowledge(Cell{1, 1}), CellKnowledge::Free);
}

TEST(TeamSharing, BackLegReceiverKeepsValuesUntilItTurnsRoundAtHome) {
    const GridShape shape(1, 4);
    auto makeAgent = [&] {
        DynaAgent a(shape, Cell{0, 0}, noPlanning(), true);
        a.mutableModel().markGoal(Cell{0, 3});
        a.setLeg(Leg::Back);
        a.setPosition(Cell{0, 1});
        a.mutablePolicy().set(Cell{0, 2}, Action::Right, 3.0f);
        return a;
    };
    DynaAgent receiver = makeAgent();
    DynaAgent reference = makeAgent(); // the same robot without the message
    const SharedPolicyValue value{{Cell{0, 2}, Action::Right}, 7.0f};
    receiver.receivePolicyValue(value);
    EXPECT_EQ(receiver.pendingPolicyValues(), 1u);
    EXPECT_EQ(receiver.policy(), reference.policy()); // nothing averaged into the back leg

    Random r1(5), r2(5);
    const RealStepReport a = receiver.realStep(Action::Left, StepOutcome::Moved, false, true, r1);
    reference.realStep(Action::Left, StepOutcome::Moved, false, true, r2);
    ASSERT_TRUE(a.legEnded);
    EXPECT_EQ(receiver.leg(), Leg::Forward);
    EXPECT_EQ(receiver.pendingPolicyValues(), 0u);
    // After the turn the value is averaged into the (transformed, goal-directed) table.
    const float before = reference.policy().value(Cell{0, 2}, Action::Right);
    EXPECT_FLOAT_EQ(receiver.policy().value(Cell{0, 2}, Action::Right), (before + 7.0f) / 2);
    PolicyTable expected = reference.policy();
    expected.set(Cell{0, 2}, Action::Right, (before + 7.0f) / 2);
    EXPECT_EQ(receiver.policy(), expected);
}

TEST(TeamSharing, BackLegStepIsSentAsItsTransformationPartner) {
    DynaAgent agent(GridShape(1, 4), Cell{0, 0}, noPlanning(), true);
    agent.mutableModel().markGoal(Cell{0, 3});
    Random rng(3);
    // Forward leg: the entry itself.
    const RealStepReport f = agent.realStep(Action::Right, StepOutcome::Moved, false, true, rng);
    ASSERT_TRUE(f.shared);
    EXPECT_EQ(f.shared->entry, (PolicyEntry{Cell{0, 0}, Action::Right}));
    EXPECT_FLOAT_EQ(f.shared->value, agent.policy().value(Cell{0, 0}, Action::Right));
    // Back leg: (x, a) travels as (neighbour(x, a), opposite(a)), the same value.
    agent.setLeg(Leg::Back);
    agent.setPosition(Cell{0, 2});
    const RealStepReport b = agent.realStep(Action::Left, StepOutcome::Moved, false, true, rng);
    ASSERT_TRUE(b.shared);
    EXPECT_EQ(b.shared->entry, (PolicyEntry{Cell{0, 1}, Action::Right}));
    EXPECT_FLOAT_EQ(b.shared->value, agent.policy().value(Cell{0, 2}, Action::Left));
    // A forced move shares nothing (it taught the robot nothing).
    const RealStepReport forced =
        agent.realStep(Action::Right, StepOutcome::Moved, false, false, rng);
    EXPECT_FALSE(forced.shared);
}

TEST(TeamChannel, DeliversToEveryoneButTheSender) {
    LossyTeamChannel channel(3, 0.0, 0.0, 1);
    channel.broadcast({1, ObstacleMessage{Cell{2, 2}}});
    channel.broadcast({1, SharedPolicyValue{{Cell{0, 1}, Action::Down}, 2.5f}});
    EXPECT_TRUE(channel.take(1).empty());
    for (int r : {0, 2}) {
        const std::vector<TeamPayload> in = channel.take(r);
        ASSERT_EQ(in.size(), 2u);
        EXPECT_EQ(std::get<ObstacleMessage>(in[0]).cell, (Cell{2, 2}));
        EXPECT_FLOAT_EQ(std::get<SharedPolicyValue>(in[1]).value, 2.5f); // no noise: exact
        EXPECT_TRUE(channel.take(r).empty());                            // taken once
    }
    EXPECT_EQ(channel.delivered(), 4);
}

TEST(TeamChannel, LossDropsThatShareOfDeliveries) {
    LossyTeamChannel all(2, 1.0, 0.0, 1);
    LossyTeamChannel some(2, 0.3, 0.0, 1);
    for (int i = 0; i < 4000; ++i) {
        all.broadcast({0, GoalMessage{Cell{0, 0}}});
        some.broadcast({0, GoalMessage{Cell{0, 0}}});
    }
    EXPECT_TRUE(all.take(1).empty());
    EXPECT_EQ(all.lost(), 4000);
    EXPECT_NEAR(static_cast<double>(some.lost()) / 4000, 0.3, 0.03);
}

TEST(TeamChannel, NoiseIsSeededGaussian) {
    const std::vector<float> a = sharedValues(11, 0.5, 3000);
    EXPECT_EQ(a, sharedValues(11, 0.5, 3000)); // same seed, same values
    const std::vector<float> b = sharedValues(12, 0.5, 3000);
    ASSERT_EQ(b.size(), a.size());
    int differ = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        differ += a[i] != b[i];
    EXPECT_EQ(differ, static_cast<int>(a.size())); // another seed, other values
    double sum = 0, squares = 0;
    for (float v : a) {
        sum += v - 1.0;
        squares += (v - 1.0) * (v - 1.0);
    }
    EXPECT_NEAR(sum / a.size(), 0.0, 0.05);
    EXPECT_NEAR(std::sqrt(squares / a.size()), 0.5, 0.05);
}

TEST(TeamChannel, NoiseDoesNotTouchPositions) {
    LossyTeamChannel channel(2, 0.0, 3.0, 4);
    channel.broadcast({0, ObstacleMessage{Cell{1, 2}}});
    channel.broadcast({0, GoalMessage{Cell{3, 4}}});
    const std::vector<TeamPayload> in = channel.take(1);
    ASSERT_EQ(in.size(), 2u);
    EXPECT_EQ(std::get<ObstacleMessage>(in[0]).cell, (Cell{1, 2}));
    EXPECT_EQ(std::get<GoalMessage>(in[1]).cell, (Cell{3, 4}));
}

TEST(TeamCooperation, GoalFoundByOneRobotIsKnownToTheOthersAtOnce) {
    const Maze maze = mazeFile("dyna-maze.maze");
    for (double loss : {0.0, 1.0}) {
        ExperimentConfig c; // cooperative, 2 robots
        c.loss = loss;
        GridExecutor ex(maze, c, 1);
        bool checked = false;
        ex.onLegEnded = [&](const LegRecord& l) {
            if (checked || l.leg != Leg::Forward) return;
            checked = true;
            const int other = l.robot == 1 ? 1 : 0;
            const bool otherKnows = ex.robots()[other].agent.model().goal().has_value();
            const bool otherWasThere =
                ex.robots()[other].agent.leg() == Leg::Back || ex.robots()[other].trial > 1;
            if (loss == 0.0)
                EXPECT_TRUE(otherKnows);
            else
                EXPECT_EQ(otherKnows, otherWasThere);
        };
        ex.runToEnd();
        EXPECT_TRUE(checked);
    }
}

TEST(TeamCooperation, ReceiverAveragesTheSendersNewValue) {
    // One tick with planning off: robot 2 ends it with w = (0 + value) / 2 for robot 1's entry.
    const Maze maze = mazeText("S...\n....\n2..G\n");
    ExperimentConfig c;
    c.params.planningSteps = 0;
    int checked = 0;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
        c.seed = seed;
        GridExecutor ex(maze, c, 1);
        std::optional<TraceRecord> first;
        ex.onTrace = [&](const TraceRecord& t) {
            if (t.robot == 1) first = t;
        };
        ex.tick();
        ASSERT_TRUE(first && first->action);
        if (first->deadlock) continue;
        const float sent = ex.robots()[0].agent.policy().value(first->from, *first->action);
        ASSERT_NE(sent, 0.0f);
        EXPECT_FLOAT_EQ(ex.robots()[1].agent.policy().value(first->from, *first->action), sent / 2);
        ++checked;
    }
    EXPECT_GE(checked, 4);
}

TEST(TeamCooperation, LossOneIsIndependentLearning) {
    // With every message lost, each robot learns exactly as it would alone (its own random stream
    // is untouched by the channel's draws), step for step, until another robot physically gets in
    // its way (the first step a deadlock rule decides for it).
    const Maze maze = mazeFile("open-12x12.maze");
    ExperimentConfig alone;
    alone.mode = ExperimentMode::Symmetric;
    alone.robots = 1;
    ExperimentConfig team;
    team.loss = 1.0;
    team.noise = 2.0; // noise draws too must not leak into the robots' streams
    ExperimentConfig sharing = team;
    sharing.loss = 0.0;
    auto trace = [&](const ExperimentConfig& c, int run) {
        GridExecutor ex(maze, c, run);
        std::vector<TraceRecord> t;
        ex.onTrace = [&](const TraceRecord& r) {
            if (r.robot == 1) t.push_back(r);
        };
        ex.runToEnd();
        return t;
    };
    auto same = [](const TraceRecord& a, const TraceRecord& b) {
        return a.tick == b.tick && a.from == b.from && a.to == b.to && a.action == b.action;
    };
    long compared = 0, differingWithSharing = 0;
    for (int run = 1; run <= 6; ++run) {
        const std::vector<TraceRecord> ref = trace(alone, run);
        const std::vector<TraceRecord> mine = trace(team, run);
        std::size_t i = 0;
        for (; i < std::min(ref.size(), mine.size()) && !mine[i].deadlock; ++i) {
            ASSERT_TRUE(same(mine[i], ref[i])) << "run " << run << " tick " << mine[i].tick;
            ++compared;
        }
        EXPECT_TRUE(i == mine.size() || mine[i].deadlock);
        const std::vector<TraceRecord> shared = trace(sharing, run);
        std::size_t j = 0;
        while (j < std::min(ref.size(), shared.size()) && !shared[j].deadlock &&
               same(shared[j], ref[j]))
            ++j;
        differingWithSharing += j < shared.size() && !shared[j].deadlock;
    }
    EXPECT_GE(compared, 300);
    EXPECT_GE(differingWithSharing, 3); // with messages, the comparison above would fail
}

TEST(TeamCooperation, NoisyRunIsReproducible) {
    const Maze maze = mazeFile("dyna-maze.maze");
    ExperimentConfig c;
    c.noise = 1.0;
    c.loss = 0.2;
    auto steps = [&](std::uint64_t seed) {
        ExperimentConfig s = c;
        s.seed = seed;
        std::vector<int> out;
        for (const LegRecord& l : runLegs(maze, s))
            out.push_back(l.steps);
        return out;
    };
    EXPECT_EQ(steps(7), steps(7));
    EXPECT_NE(steps(7), steps(8));
}
