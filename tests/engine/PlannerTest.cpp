#include "PlannerQueue.h"
#include "experiment/GridExecutor.h"
#include "experiment/TrialStatistics.h"
#include "grid/MazeFormat.h"
#include "grid/MazeGenerator.h"
#include "grid/MovingAiMap.h"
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
    p.planner = "dyna-q";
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
    prioritized.planner = "prioritized";
    const double u = learn(maze, uniform, 12, 6).first;
    const double p = learn(maze, prioritized, 12, 6).first;
    EXPECT_LT(p, 0.9 * u) << "uniform " << u << " prioritized " << p;
}

TEST(Planners, EveryPlannerWorksSymmetricallyAndInATeam) {
    for (const char* kind : {"dyna-pi", "dyna-q", "prioritized"}) {
        ExperimentConfig c;
        c.params.planner = kind;
        c.trials = 3;
        int legs = 0;
        GridExecutor ex(dynaMaze(), c, 1);
        ex.onLegEnded = [&](const LegRecord& l) {
            ++legs;
            EXPECT_FALSE(l.capped) << kind;
        };
        ex.runToEnd();
        EXPECT_EQ(legs, 2 * 2 * 3) << kind; // 2 robots, 3 trials of 2 legs
    }
}

TEST(SweepQueue, HoldsEachStateOnceAndPopsInPriorityOrder) {
    SweepQueue q(6);
    for (int x : {4, 1, 5, 0, 2})
        q.push(x, 0.1f * static_cast<float>(x + 1));
    q.push(0, 2.0f); // raised to the top
    q.push(5, 0.2f); // lower than queued: unchanged
    q.push(3, 0.3f); // ties with 2 (0.3): the smaller index first
    EXPECT_EQ(q.size(), 6);
    std::vector<int> order;
    int x = -1;
    while (q.pop(x))
        order.push_back(x);
    EXPECT_EQ(order, (std::vector<int>{0, 5, 4, 2, 3, 1}));
    q.push(2, 1.0f);
    q.clear();
    EXPECT_TRUE(q.empty());
    EXPECT_FALSE(q.contains(2));
}

namespace {

Maze shippedRandomMap() {
    std::ifstream in(COOPDYNA_MAZE_DIR "/movingai/random-32-32-10.map");
    std::stringstream s;
    s << in.rdbuf();
    return parseMovingAiMap(s.str(), "random-32-32-10.map", "random-32-32-10");
}

} // namespace

TEST(Planners, PrioritizedSweepingConvergesOnTheBenchmarkMap) {
    // One symmetric robot, K = 100, the defaults (gamma auto): trials 6-10 close to the shortest
    // path, and far fewer real steps than uniform Dyna-PI (docs/planners.md has the curves).
    const Maze maze = shippedRandomMap();
    const int shortest = *shortestPathLength(maze, *maze.markedHome(1), maze.goal());
    auto run = [&](const char* kind, TrialStatistics& stats) {
        ExperimentConfig c;
        c.mode = ExperimentMode::Symmetric;
        c.robots = 1;
        c.trials = 10;
        c.params.planner = kind;
        c.params.autoGamma = true;
        long total = 0;
        for (int r = 1; r <= 3; ++r) {
            GridExecutor ex(maze, c, r);
            ex.onLegEnded = [&](const LegRecord& l) {
                EXPECT_FALSE(l.capped);
                total += l.steps;
                stats.add(l);
            };
            ex.runToEnd();
        }
        return total;
    };
    TrialStatistics ps, uniform;
    const long psSteps = run("prioritized", ps);
    const long uniformSteps = run("dyna-pi", uniform);
    EXPECT_LE(ps.summary(1, 10).meanSteps, 1.5 * shortest) << ps.summary(1, 10).meanSteps;
    EXPECT_LT(psSteps, uniformSteps / 2) << psSteps << " vs " << uniformSteps;
}

TEST(Planners, AReceivedGoalSeedsTheSweep) {
    // A robot that knows the whole Dyna maze but not the goal is told where it is: the sweeps of
    // its next planning alone make its policy lead home -> goal by a shortest path.
    const Maze maze = dynaMaze();
    DynaParameters p;
    p.planner = "prioritized";
    p.gamma = 0.95;
    DynaAgent agent(maze.shape(), *maze.markedHome(1), p, true);
    for (int r = 0; r < maze.rows(); ++r)
        for (int c = 0; c < maze.cols(); ++c) {
            if (maze.isObstacle({r, c}))
                agent.mutableModel().markObstacle({r, c});
            else
                agent.mutableModel().markFree({r, c});
        }
    agent.receiveGoal(maze.goal());
    Random rng(1);
    agent.plan(rng, 4 * 54 * 20); // 20 backups per cell
    Cell at = *maze.markedHome(1);
    int steps = 0;
    while (!(at == maze.goal()) && steps < 100) {
        const auto arrow = agent.policy().arrow(maze.shape().indexOf(at));
        ASSERT_TRUE(arrow.has_value()) << at.row << "," << at.col;
        at = neighbour(at, *arrow);
        ASSERT_TRUE(maze.isFree(at));
        ++steps;
    }
    EXPECT_EQ(steps, 14);
}

TEST(Planners, AutoGammaFollowsTheMazeSize) {
    EXPECT_DOUBLE_EQ(autoDiscount(32, 32), 1.0 - 1.0 / 64);
    EXPECT_DOUBLE_EQ(autoDiscount(3, 3), 0.9); // never below the paper's
    ExperimentConfig c;
    c.params.autoGamma = true;
    c.robots = 1;
    const GridExecutor ex(shippedRandomMap(), c, 1);
    EXPECT_DOUBLE_EQ(ex.robots()[0].agent.parameters().gamma, 1.0 - 1.0 / 64);
}

namespace {

// A fresh prioritized robot at the top-left corner of an open 3x3 arena, with the goal unknown.
DynaAgent cornerRobot(const char* rule) {
    DynaParameters p;
    p.planner = "prioritized";
    p.gamma = 0.99;
    p.plannerOptions.set("sweep-policy", rule);
    return DynaAgent(GridShape{3, 3}, Cell{0, 0}, p, true);
}

} // namespace

TEST(Planners, ABackupRanksTheActionsByTheirValues) {
    // The robot at (0,0) knows (0,1) free with a value of -0.2; (1,0) is unknown, worth 0 while
    // the goal is unknown (the pull outwards); left and up are the edge. One backup of the cell:
    // both moves are better than the plateau value the cell starts from. The accumulated TD step
    // (td) lifts both to the limit and the robot cannot tell the unknown cell from the known one;
    // the row from the action values (values) prefers the unknown cell by (0.2 gamma) / c step
    // costs, within the limit.
    for (const std::string rule : {"values", "td"}) {
        DynaAgent agent = cornerRobot(rule.c_str());
        agent.mutableModel().markFree({0, 1});
        agent.mutableEvaluation(Leg::Forward)[GridShape{3, 3}.indexOf({0, 1})] = -0.2f;
        Random rng(1);
        agent.plan(rng, kActionCount); // one full backup: the robot's own cell
        const auto pi = agent.policy().probabilities(0);
        const double down = pi[index(Action::Down)], right = pi[index(Action::Right)];
        if (rule == "td") {
            EXPECT_FLOAT_EQ(agent.policy().value(0, Action::Down), 8.0f);
            EXPECT_FLOAT_EQ(agent.policy().value(0, Action::Right), 8.0f);
            EXPECT_NEAR(down, right, 1e-9);
        } else {
            EXPECT_FLOAT_EQ(agent.policy().value(0, Action::Down), 8.0f);
            EXPECT_FLOAT_EQ(agent.policy().value(0, Action::Right), 0.0f); // 8 - 0.198 * 400
            EXPECT_GT(down, 0.99);
        }
    }
}

TEST(Planners, ABumpedObstacleSeedsTheSweepAtItsNeighbours) {
    // The robot at (0,0) bumps into (0,1); its known neighbour (1,1) valued that cell as open, so
    // its backup is stale: the values rule queues it (as for a received obstacle), td does not.
    // No planning after the step (K = 0), so the queue is seen as the step left it.
    const GridShape shape{3, 3};
    for (const std::string rule : {"values", "td"}) {
        DynaParameters p = cornerRobot(rule.c_str()).parameters();
        p.planningSteps = 0;
        DynaAgent agent(shape, Cell{0, 0}, p, true);
        agent.mutableModel().markFree({1, 0});
        agent.mutableModel().markFree({1, 1});
        Random rng(1);
        const RealStepReport r =
            agent.realStep(Action::Right, StepOutcome::BlockedByObstacle, false, true, rng);
        ASSERT_TRUE(r.discoveredObstacle.has_value());
        bool queued = false;
        for (const auto& [cell, priority] : queueOf(agent))
            if (cell == shape.indexOf({1, 1})) queued = true;
        EXPECT_EQ(queued, rule == "values") << rule;
    }
}

TEST(Planners, TheRobotFocusWeighsAPriorityByTheDistanceToTheRobotWhileExploring) {
    // The robot at (0,0) bumps into (0,1); its known neighbour (1,1), two cells from the robot, is
    // seeded with priority 1 (a new wall changes its backup outright). --sweep-focus robot divides
    // that by 1 + 2 / 4 while the goal is unknown; once a goal is known the focus is off.
    const GridShape shape{3, 3};
    struct Case {
        const char* focus;
        bool goalKnown;
        float expected;
    };
    for (const Case& k : {Case{"none", false, 1.0f}, Case{"robot", false, 1.0f / 1.5f},
                          Case{"robot", true, 1.0f}}) {
        DynaParameters p = cornerRobot("values").parameters();
        p.planningSteps = 0;
        p.plannerOptions.set("sweep-focus", k.focus);
        DynaAgent agent(shape, Cell{0, 0}, p, true);
        agent.mutableModel().markFree({1, 0});
        agent.mutableModel().markFree({1, 1});
        if (k.goalKnown) agent.mutableModel().markGoal({2, 2});
        Random rng(1);
        agent.realStep(Action::Right, StepOutcome::BlockedByObstacle, false, true, rng);
        float priority = -1;
        for (const auto& [cell, pr] : queueOf(agent))
            if (cell == shape.indexOf({1, 1})) priority = pr;
        EXPECT_FLOAT_EQ(priority, k.expected) << k.focus << (k.goalKnown ? ", goal known" : "");
    }
}

TEST(Planners, APlannerParameterOutsideItsDeclarationIsRefusedNamingIt) {
    ExperimentConfig c;
    c.params.planner = "prioritized";
    c.params.plannerOptions.set("sweep-focus", "near");
    EXPECT_EQ(validate(c), "sweep-focus: 'near' is not none or robot");
    c.params.plannerOptions.set("sweep-focus", "robot");
    c.params.plannerOptions.set("epsilon", "1.5");
    EXPECT_EQ(validate(c), "epsilon: '1.5' is not in [0, 1]");
    c.params.plannerOptions.set("epsilon", "0.2");
    c.params.plannerOptions.set("zeta", "0.001");
    EXPECT_EQ(validate(c), "no planner has a parameter 'zeta'");
    c.params.planner = "dyna-x";
    EXPECT_EQ(validate(c), "planner 'dyna-x' is not dyna-pi, dyna-q, prioritized or dyna-q-plus");
}

// Dyna-PI's free-space assumption: a robot at home in a 1x6 corridor knows only home and the goal
// at the far end. Without it the unknown cells between are never planned from and stay worth 0,
// so no known state sees the goal's reward: home sinks towards the step cost's plateau. With it
// the unknown cells are planned like free ones once the goal is known, the reward reaches home
// through them, and the policy at home points along the corridor. While the goal is unknown the
// rule changes nothing (the same draws, the same tables).
TEST(Planners, FreeSpaceLetsDynaPiValueARouteThroughUnseenCells) {
    const GridShape shape{1, 6};
    DynaParameters p;
    p.gamma = 0.9;
    for (bool freeSpace : {false, true}) {
        p.freeSpace = freeSpace;
        DynaAgent agent(shape, Cell{0, 0}, p, true);
        agent.receiveGoal({0, 5});
        Random rng(7);
        agent.plan(rng, 20000);
        const auto& v = agent.evaluation(Leg::Forward);
        if (freeSpace) {
            EXPECT_GT(v[shape.indexOf({0, 1})], 0.5f);
            EXPECT_GT(v[0], 0.5f); // about gamma^4 - the step costs: the goal is 5 steps away
            EXPECT_GT(agent.policy().probabilities(0)[index(Action::Right)], 0.99);
        } else {
            for (int c = 1; c <= 4; ++c)
                EXPECT_EQ(v[shape.indexOf({0, c})], 0.0f);
            EXPECT_LT(v[0], 0.0f);
        }
    }
    p.freeSpace = false;
    DynaAgent off(shape, Cell{0, 0}, p, true);
    p.freeSpace = true;
    DynaAgent on(shape, Cell{0, 0}, p, true);
    Random a(3), b(3);
    off.plan(a, 5000);
    on.plan(b, 5000);
    EXPECT_EQ(off.evaluation(Leg::Forward), on.evaluation(Leg::Forward));
    EXPECT_EQ(a.bits(), b.bits());
}

// Where the rule applies: auto (the project's) only with --planning auto, so fixed-K runs are those
// of the paper's rule; on and off whatever the planning; the paper preset is off.
TEST(Planners, FreeSpaceAutoFollowsThePlanningMode) {
    ExperimentConfig c;
    applyRulesPreset(RulesPreset::Project, c);
    EXPECT_EQ(c.freeSpace, FreeSpaceRule::Auto);
    EXPECT_FALSE(freeSpaceFor(c));
    c.planning = PlanningMode::Auto;
    EXPECT_TRUE(freeSpaceFor(c));
    c.freeSpace = FreeSpaceRule::Off;
    EXPECT_FALSE(freeSpaceFor(c));
    c.planning = PlanningMode::Fixed;
    c.freeSpace = FreeSpaceRule::On;
    EXPECT_TRUE(freeSpaceFor(c));
    applyRulesPreset(RulesPreset::Paper, c);
    EXPECT_EQ(c.freeSpace, FreeSpaceRule::Off);
    c.planning = PlanningMode::Auto;
    EXPECT_FALSE(freeSpaceFor(c));
}
