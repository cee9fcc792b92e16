// Worlds that change (issue 29): changeProblem/changeMaze, sensing a change, sharing it, the
// planners' reaction, scripted changes and their checkpoints.
#include "experiment/Checkpoint.h"
#include "experiment/GridExecutor.h"
#include "grid/MazeFormat.h"
#include "learning/StaleCells.h"
#include "team/TeamChannel.h"

#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace coopdyna;

namespace {

Maze worldFile(const std::string& name) {
    std::ifstream in(std::string(COOPDYNA_MAZE_DIR "/") + name);
    std::stringstream s;
    s << in.rdbuf();
    return parseMaze(s.str(), name);
}

ExperimentConfig classicConfig(const std::string& planner) {
    ExperimentConfig c;
    c.mode = ExperimentMode::Dyna;
    c.robots = 1;
    c.trials = 1000000;
    c.params.planner = planner;
    c.params.planningSteps = 10;
    return c;
}

DynaParameters paramsFor(const std::string& planner) {
    DynaParameters p;
    p.planner = planner;
    if (planner == "dyna-q" || planner == "dyna-q-plus") {
        p.alpha = 1;
        p.gamma = 0.95;
        p.stepCost = 0;
    }
    return p;
}

// Steps of the greedy path (the largest policy value, first on ties) from `from` to the goal in
// `maze`, or -1 if it does not arrive within 100 steps.
int greedySteps(const DynaAgent& agent, const Maze& maze, Cell from) {
    Cell at = from;
    for (int steps = 0; steps < 100; ++steps) {
        if (at == maze.goal()) return steps;
        const int x = maze.shape().indexOf(at);
        Action best = Action::Up;
        for (Action a : kAllActions)
            if (agent.policy().value(x, a) > agent.policy().value(x, best)) best = a;
        const Cell next = neighbour(at, best);
        if (maze.isFree(next)) at = next;
    }
    return -1;
}

// The obstacles and the goal (a checkpoint does not keep the maze's name).
std::string layout(const Maze& maze) {
    std::string out = std::to_string(maze.goal().row) + "," + std::to_string(maze.goal().col);
    for (int i = 0; i < maze.shape().cellCount(); ++i)
        out += maze.isObstacle(maze.shape().cellAt(i)) ? '#' : '.';
    return out;
}

std::vector<std::string> finishWithSteps(GridExecutor& ex) {
    std::vector<std::string> legs;
    ex.onLegEnded = [&](const LegRecord& l) {
        legs.push_back(std::to_string(l.robot) + "/" + std::to_string(l.trial) + legName(l.leg) +
                       ":" + std::to_string(l.steps) + "@" + std::to_string(ex.realSteps()));
    };
    ex.runToEnd();
    return legs;
}

} // namespace

TEST(WorldChange, ChangeProblemNamesWhatIsWrongAndAFailedChangeChangesNothing) {
    const Maze before = worldFile("shortcut-maze.maze");
    const Maze after = worldFile("shortcut-maze-after.maze");
    GridExecutor ex(before, classicConfig("dyna-q"), 1);

    const auto size = ex.changeProblem(Maze(5, 9));
    ASSERT_TRUE(size);
    EXPECT_NE(size->find("5 x 9"), std::string::npos) << *size;

    Maze home = after;
    home.setObstacle({5, 3}, true);
    const auto onHome = ex.changeProblem(home);
    ASSERT_TRUE(onHome);
    EXPECT_NE(onHome->find("robot 1's home (5, 3)"), std::string::npos) << *onHome;

    Maze goal = after;
    goal.setObstacle({0, 8}, true);
    const auto onGoal = ex.changeProblem(goal);
    ASSERT_TRUE(onGoal);
    EXPECT_NE(onGoal->find("the goal (0, 8)"), std::string::npos) << *onGoal;

    while (ex.robots()[0].agent.position() == Cell{5, 3})
        ex.tick();
    const Cell at = ex.robots()[0].agent.position();
    Maze underRobot = after;
    underRobot.setObstacle(at, true);
    const auto stands = ex.changeProblem(underRobot);
    ASSERT_TRUE(stands);
    const std::string cell = "(" + std::to_string(at.row) + ", " + std::to_string(at.col) + ")";
    EXPECT_NE(stands->find("robot 1 stands on " + cell), std::string::npos) << *stands;
    EXPECT_THROW(ex.changeMaze(underRobot), std::invalid_argument);
    EXPECT_EQ(ex.maze(), before);
    EXPECT_FALSE(ex.mazeChanged());

    EXPECT_EQ(ex.changeProblem(after), std::nullopt);
    ex.changeMaze(after);
    EXPECT_EQ(layout(ex.maze()), layout(after));
    EXPECT_EQ(ex.maze().name(), before.name()); // the session's maze, edited
    EXPECT_TRUE(ex.mazeChanged());
}

// The map follows what the robot senses both ways: a known obstacle it can enter is free, a known
// free cell it bumps into is an obstacle; staleCells() shows where the map is wrong meanwhile.
TEST(WorldChange, ARobotRelearnsAnOpenedAndAClosedCellBySensingThem) {
    const Maze before = worldFile("shortcut-maze.maze");
    const Maze after = worldFile("shortcut-maze-after.maze");
    for (const char* planner : {"dyna-pi", "dyna-q", "prioritized"}) {
        SCOPED_TRACE(planner);
        DynaAgent agent(before.shape(), {4, 8}, paramsFor(planner), false);
        Random rng(5);
        const int gap = before.shape().indexOf({3, 8});
        RealStepReport r =
            agent.realStep(Action::Up, StepOutcome::BlockedByObstacle, false, true, rng);
        EXPECT_EQ(r.discoveredObstacle, Cell(3, 8));
        EXPECT_TRUE(staleCells(agent.model(), before).empty());
        const std::vector<StaleCell> stale = staleCells(agent.model(), after);
        ASSERT_EQ(stale.size(), 1u);
        EXPECT_EQ(stale[0], (StaleCell{{3, 8}, CellKnowledge::Obstacle}));

        r = agent.realStep(Action::Up, StepOutcome::Moved, false, true, rng); // it opened
        EXPECT_EQ(r.discoveredFree, Cell(3, 8));
        EXPECT_EQ(agent.model().knowledge(gap), CellKnowledge::Free);
        EXPECT_NE(
            std::find(agent.model().knownFree().begin(), agent.model().knownFree().end(), gap),
            agent.model().knownFree().end());
        EXPECT_TRUE(staleCells(agent.model(), after).empty());

        r = agent.realStep(Action::Down, StepOutcome::Moved, false, true, rng);
        EXPECT_FALSE(r.discoveredFree); // (4, 8) was known free
        r = agent.realStep(Action::Up, StepOutcome::BlockedByObstacle, false, true, rng);
        EXPECT_EQ(r.discoveredObstacle, Cell(3, 8)); // closed again
        EXPECT_EQ(agent.model().knowledge(gap), CellKnowledge::Obstacle);
        EXPECT_EQ(
            std::find(agent.model().knownFree().begin(), agent.model().knownFree().end(), gap),
            agent.model().knownFree().end());
    }
}

TEST(WorldChange, ARobotThatFindsTheGoalGoneForgetsItAndLearnsTheNewOne) {
    const Maze maze = worldFile("shortcut-maze.maze");
    DynaAgent agent(maze.shape(), {0, 6}, paramsFor("dyna-q"), true);
    Random rng(3);
    agent.realStep(Action::Right, StepOutcome::Moved, false, true, rng);
    RealStepReport r = agent.realStep(Action::Right, StepOutcome::Moved, true, true, rng);
    EXPECT_TRUE(r.legEnded);
    EXPECT_EQ(agent.model().goal(), Cell(0, 8));
    // Home again, then forward to the old goal, which is not the goal any more.
    agent.setLeg(Leg::Forward);
    agent.setPosition({0, 7});
    r = agent.realStep(Action::Right, StepOutcome::Moved, false, true, rng);
    EXPECT_EQ(r.goalGone, Cell(0, 8));
    EXPECT_FALSE(r.legEnded);
    EXPECT_EQ(agent.model().goal(), std::nullopt);
    r = agent.realStep(Action::Down, StepOutcome::Moved, true, true, rng);
    EXPECT_EQ(r.discoveredGoal, Cell(1, 8));
    EXPECT_TRUE(r.legEnded);
}

// A robot that finds a change tells the team: the closed cell, the opened one, the goal gone.
TEST(WorldChange, TeamMatesLearnAChangeFromTheChannel) {
    const Maze maze = worldFile("shortcut-maze.maze");
    std::vector<DynaAgent> team{DynaAgent(maze.shape(), {4, 8}, paramsFor("dyna-pi"), true),
                                DynaAgent(maze.shape(), {5, 3}, paramsFor("dyna-pi"), true)};
    LossyTeamChannel channel(2, 0, 0, 7);
    Random rng(1);
    auto step = [&](Action a, StepOutcome o, bool goal) {
        const RealStepReport r = team[0].realStep(a, o, goal, true, rng);
        shareRealStep(channel, 0, r, 2, [&](int i) -> DynaAgent& { return team[i]; });
    };
    const int gap = maze.shape().indexOf({3, 8});
    step(Action::Up, StepOutcome::BlockedByObstacle, false);
    EXPECT_EQ(team[1].model().knowledge(gap), CellKnowledge::Obstacle);
    step(Action::Up, StepOutcome::Moved, false);
    EXPECT_EQ(team[1].model().knowledge(gap), CellKnowledge::Free);
    for (DynaAgent& a : team)
        a.receiveGoal({2, 8});                   // both were told (2, 8)
    step(Action::Up, StepOutcome::Moved, false); // robot 1 enters (2, 8): not the goal
    EXPECT_EQ(team[1].model().goal(), std::nullopt);
}

// After the shortcut opens, each planner's greedy path from the start is the long way until the
// robot senses the opened cell, and (Dyna-Q, prioritized sweeping) the shortcut once it has gone
// that way and has planned.
TEST(WorldChange, EveryPlannerTakesTheShortcutOnceItsMapKnowsIt) {
    const Maze before = worldFile("shortcut-maze.maze");
    const Maze after = worldFile("shortcut-maze-after.maze");
    for (const char* planner : {"dyna-pi", "dyna-q", "prioritized"}) {
        SCOPED_TRACE(planner);
        ExperimentConfig c = classicConfig(planner);
        c.params = paramsFor(planner);
        c.params.planningSteps = 50;
        c.stepBudget = 3000;
        GridExecutor ex(before, c, 2);
        ex.runToEnd();
        DynaAgent agent = ex.robots()[0].agent;
        Random rng(11);
        agent.setPosition({4, 8});
        if (agent.model().knowledge(before.shape().indexOf({3, 8})) != CellKnowledge::Obstacle)
            agent.realStep(Action::Up, StepOutcome::BlockedByObstacle, false, true, rng, 0);
        agent.plan(rng, 20000);
        const int longWay = greedySteps(agent, before, {5, 3});
        EXPECT_GE(longWay, 16);
        EXPECT_LE(longWay, 20);
        EXPECT_GE(greedySteps(agent, after, {5, 3}), 16); // it does not know the shortcut yet
        // The robot goes the new way once (right along the bottom, up through the gap): the
        // planning alone then makes it the policy's.
        agent.setPosition({5, 3});
        RealStepReport r;
        for (int k = 0; k < 5; ++k)
            agent.realStep(Action::Right, StepOutcome::Moved, false, true, rng, 0);
        for (int k = 0; k < 5; ++k) {
            r = agent.realStep(Action::Up, StepOutcome::Moved, k == 4, true, rng, 0);
            if (k == 1) {
                EXPECT_EQ(r.discoveredFree, Cell(3, 8));
            }
        }
        EXPECT_TRUE(r.legEnded);
        agent.plan(rng, 20000);
        if (std::string(planner) == "dyna-pi") {
            // Dyna-PI's policy stays where its saturated values hold it (w = 8 on the old way:
            // eq. (1) almost never draws the other actions there, in planning or for real), but
            // its evaluation now values the gap as the cell two steps from the goal.
            EXPECT_GT(agent.evaluation(Leg::Forward)[after.shape().indexOf({3, 8})], 0.5f);
        } else {
            EXPECT_EQ(greedySteps(agent, after, {5, 3}), 10);
        }
    }
}

TEST(WorldChange, AScriptedChangeWaitsWhileARobotStandsOnItsNewObstacle) {
    const Maze before = worldFile("shortcut-maze.maze");
    ExperimentConfig c = classicConfig("dyna-q");
    c.stepBudget = 400;
    // Where the robot stands after 200 steps of this run.
    GridExecutor probe(before, c, 1);
    while (probe.realSteps() < 200)
        probe.tick();
    const Cell at = probe.robots()[0].agent.position();
    ASSERT_NE(at, Cell(5, 3));
    Maze blocked = before;
    blocked.setObstacle(at, true);
    c.changes = {WorldChange{200, blocked, "blocked.maze"}};
    GridExecutor ex(before, c, 1);
    long appliedAt = -1;
    ex.onChange = [&](std::size_t i, long steps) {
        EXPECT_EQ(i, 0u);
        appliedAt = steps;
    };
    while (ex.realSteps() < 200)
        ex.tick();
    EXPECT_EQ(ex.robots()[0].agent.position(), at); // the same run so far
    ex.tick();
    EXPECT_EQ(ex.changesApplied(), 0u); // it stood there at the decision
    ex.runToEnd();
    EXPECT_EQ(ex.changesApplied(), 1u);
    EXPECT_GT(appliedAt, 200);
    EXPECT_EQ(ex.maze(), blocked); // the same name: made from the run's maze
    EXPECT_EQ(ex.realSteps(), 400);
    EXPECT_TRUE(ex.finished());
}

TEST(WorldChange, AChangeThatCanNeverApplyIsRefusedWhenTheRunIsMade) {
    ExperimentConfig c = classicConfig("dyna-q");
    Maze goal = worldFile("shortcut-maze-after.maze");
    goal.setObstacle({0, 8}, true);
    c.changes = {WorldChange{10, goal, "bad.maze"}};
    try {
        GridExecutor ex(worldFile("shortcut-maze.maze"), c, 1);
        FAIL() << "accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("change 1 (step 10, bad.maze): the goal (0, 8)"),
                  std::string::npos)
            << e.what();
    }
    c.changes = {WorldChange{10, worldFile("shortcut-maze.maze"), ""},
                 WorldChange{5, worldFile("shortcut-maze.maze"), ""}};
    ASSERT_TRUE(validate(c));
    EXPECT_NE(validate(c)->find("order"), std::string::npos);
}

// Checkpoints of a run with scripted changes carry the world and the team's step count: a run
// restored before, at and after the change ends as the uninterrupted one; a run without them
// writes no world line (old checkpoints and fixtures read as before).
TEST(WorldChange, ARunWithScriptedChangesResumesExactlyFromAnyTick) {
    const Maze before = worldFile("blocking-maze.maze");
    const Maze after = worldFile("blocking-maze-after.maze");
    const std::vector<std::pair<std::string, std::pair<std::string, std::string>>> planners{
        {"dyna-pi", {"", ""}},     {"dyna-pi", {"pi-bonus", "0.001"}},
        {"dyna-q", {"", ""}},      {"dyna-q", {"q-model", "tried"}},
        {"dyna-q-plus", {"", ""}}, {"dyna-q-plus", {"q-model", "tried"}},
        {"prioritized", {"", ""}}};
    for (const auto& [planner, option] : planners) {
        for (int robots : {1, 2}) {
            SCOPED_TRACE(planner + " " + option.first + " " + std::to_string(robots));
            ExperimentConfig c = classicConfig(planner);
            if (!option.first.empty()) c.params.plannerOptions.set(option.first, option.second);
            if (robots > 1) {
                c.mode = ExperimentMode::Cooperative;
                c.robots = robots;
            }
            c.changes = {WorldChange{250, after, "after"}, WorldChange{500, before, "before"}};
            c.stepBudget = 900;
            GridExecutor whole(before, c, 1);
            const std::vector<std::string> expected = finishWithSteps(whole);
            const std::string end = writeCheckpoint(whole);
            EXPECT_NE(end.find("\nworld steps "), std::string::npos);
            EXPECT_EQ(whole.changesApplied(), 2u);
            for (long tick : {60L, 200L, 300L}) {
                GridExecutor part(before, c, 1);
                std::vector<std::string> legs;
                part.onLegEnded = [&](const LegRecord& l) {
                    legs.push_back(std::to_string(l.robot) + "/" + std::to_string(l.trial) +
                                   legName(l.leg) + ":" + std::to_string(l.steps) + "@" +
                                   std::to_string(part.realSteps()));
                };
                while (part.ticks() < tick && !part.finished())
                    part.tick();
                const std::string saved = writeCheckpoint(part);
                GridExecutor resumed(before, c, 1);
                restoreCheckpoint(resumed, saved, "saved");
                EXPECT_EQ(writeCheckpoint(resumed), saved);
                EXPECT_EQ(resumed.maze(), part.maze()); // name, cell side and homes too
                const std::vector<std::string> rest = finishWithSteps(resumed);
                legs.insert(legs.end(), rest.begin(), rest.end());
                EXPECT_EQ(legs, expected);
                EXPECT_EQ(writeCheckpoint(resumed), end);
            }
        }
    }
    ExperimentConfig plain = classicConfig("dyna-q");
    plain.trials = 3;
    GridExecutor ex(before, plain, 1);
    ex.tick();
    EXPECT_EQ(writeCheckpoint(ex).find("\nworld"), std::string::npos);
}

TEST(WorldChange, ACheckpointOfAnotherWorldIsReadIntoTheRun) {
    const Maze before = worldFile("shortcut-maze.maze");
    const Maze after = worldFile("shortcut-maze-after.maze");
    ExperimentConfig c = classicConfig("dyna-q");
    GridExecutor ex(before, c, 1);
    ex.tick();
    ex.changeMaze(after);
    const std::string saved = writeCheckpoint(ex);
    GridExecutor resumed(before, c, 1);
    restoreCheckpoint(resumed, saved, "saved");
    EXPECT_EQ(layout(resumed.maze()), layout(after));
    EXPECT_TRUE(resumed.mazeChanged());
    std::string bad = saved;
    bad.replace(bad.find("cells ") + 6, 1, "x");
    GridExecutor untouched(before, c, 1);
    EXPECT_THROW(restoreCheckpoint(untouched, bad, "bad"), CheckpointError);
    EXPECT_EQ(untouched.maze(), before);
}

namespace {

// The book's experiment (Sutton & Barto, Examples 8.2 and 8.3): one robot, classic Dyna, a step
// budget, the change at `at`; the mean over `runs` of the rewards (goal arrivals) after it.
double rewardsAfterChange(const std::string& maze, const std::string& planner, int n, double kappa,
                          long at, long budget, int runs) {
    ExperimentConfig c = classicConfig(planner);
    c.params.alpha = 1;
    c.params.gamma = 0.95;
    c.params.stepCost = 0;
    c.params.planningSteps = n;
    c.params.plannerOptions.set("kappa", numberText(kappa));
    c.stepBudget = budget;
    c.changes = {WorldChange{at, worldFile(maze + "-after.maze"), "after"}};
    long total = 0;
    for (int run = 1; run <= runs; ++run) {
        GridExecutor ex(worldFile(maze + ".maze"), c, run);
        ex.onLegEnded = [&](const LegRecord&) {
            if (ex.realSteps() > at) ++total;
        };
        ex.runToEnd();
    }
    return static_cast<double>(total) / runs;
}

} // namespace

// Figure 8.5: after the shortcut opens Dyna-Q+ takes it (about 10 steps an episode with epsilon
// 0.1: more than 3000 / 14 rewards in the last 3000 steps) and Dyna-Q keeps the long way (16).
TEST(DynaQPlus, FindsTheShortcutThatDynaQMisses) {
    const double q = rewardsAfterChange("shortcut-maze", "dyna-q", 50, 0, 3000, 6000, 10);
    const double plus =
        rewardsAfterChange("shortcut-maze", "dyna-q-plus", 50, 1e-3, 3000, 6000, 10);
    EXPECT_LT(q, 3000.0 / 15);    // the long way: 16 steps and more
    EXPECT_GT(plus, 3000.0 / 14); // the shortcut: 10 steps, more with exploring
    EXPECT_GT(plus, 1.1 * q);
}

// Figure 8.4: after the wall blocks the short way both find the new one; Dyna-Q+ sooner.
TEST(DynaQPlus, BothRecoverFromTheBlockingMazeDynaQPlusSooner) {
    const double q = rewardsAfterChange("blocking-maze", "dyna-q", 10, 0, 1000, 3000, 10);
    const double plus =
        rewardsAfterChange("blocking-maze", "dyna-q-plus", 10, 1e-4, 1000, 3000, 10);
    EXPECT_GT(q, 2000.0 / 16 / 3); // it recovers: a third of the rewards the new way allows
    EXPECT_GT(plus, q);
}

// The bonus itself: a robot that has walked up and down a corridor for a while has never tried
// (0, 0) -> left; with kappa, planning values that action above 0 (Dyna-Q+: r = 0 + kappa sqrt(tau)
// back to the same state; Dyna-PI: its w rises over the untried action's start), without it not.
TEST(ExplorationBonus, PlanningValuesLongUntriedActionsOnlyWithKappa) {
    const GridShape shape(1, 6);
    for (const char* planner : {"dyna-q-plus", "dyna-pi"}) {
        for (double kappa : {0.0, 0.01}) {
            SCOPED_TRACE(std::string(planner) + " kappa " + std::to_string(kappa));
            DynaParameters p = paramsFor(planner);
            p.gamma = 0.9;
            p.plannerOptions.set(std::string(planner) == "dyna-pi" ? "pi-bonus" : "kappa",
                                 numberText(kappa));
            DynaAgent agent(shape, {0, 0}, p, false);
            Random rng(9);
            for (int k = 0; k < 200; ++k) // right and back between (0, 0) and (0, 2)
                agent.realStep(k % 4 < 2 ? Action::Right : Action::Left, StepOutcome::Moved, false,
                               true, rng, 0);
            const float before = agent.policy().value(0, Action::Up);
            agent.plan(rng, 4000);
            const float after = agent.policy().value(0, Action::Up); // never tried: off the grid
            if (kappa > 0)
                EXPECT_GT(after, before + 0.05f);
            else
                EXPECT_LE(after, before + 1e-6f);
        }
    }
}
