#include "experiment/Checkpoint.h"

#include "PlannerQueue.h"
#include "grid/MazeFormat.h"
#include "team/YieldDeadlockRule.h"

#include <fstream>
#include <gtest/gtest.h>
#include <limits>
#include <sstream>

using namespace coopdyna;

namespace {

Maze mazeFile(const std::string& name) {
    std::ifstream in(std::string(COOPDYNA_MAZE_DIR "/") + name);
    std::stringstream s;
    s << in.rdbuf();
    return parseMaze(s.str(), name);
}

std::vector<std::string> finish(GridExecutor& ex) {
    std::vector<std::string> legs;
    ex.onLegEnded = [&](const LegRecord& l) {
        legs.push_back(std::to_string(l.robot) + "/" + std::to_string(l.trial) + legName(l.leg) +
                       ":" + std::to_string(l.steps) + "," + std::to_string(l.deadlocks));
    };
    ex.runToEnd();
    return legs;
}

} // namespace

TEST(Checkpoint, RestoredRunContinuesExactlyAsTheUninterruptedOne) {
    for (const char* rule : {"random", "yield"}) {
        ExperimentConfig c;
        c.deadlock = rule;
        c.loss = 0.3;
        c.noise = 0.2;
        const Maze maze = mazeFile("paper-two-robots.maze");
        GridExecutor original(maze, c, 3);
        for (int i = 0; i < 150; ++i)
            original.tick();
        const std::string saved = writeCheckpoint(original);

        GridExecutor restored(maze, c, 3);
        restoreCheckpoint(restored, saved, "saved.checkpoint");
        EXPECT_EQ(writeCheckpoint(restored), saved);
        EXPECT_EQ(restored.ticks(), 150);
        EXPECT_EQ(finish(restored), finish(original));
    }
}

// Issue 15: every piece of state that decides the future is in the text. For each planner, deadlock
// rule and events, a three-robot run in a one-cell corridor is checkpointed at many ticks (inside
// the yield rule's joint plans, with the prioritized planner's queue full), restored into a new
// executor, and both are run to the end: same legs, same final text.
TEST(Checkpoint, EveryPlannerAndDeadlockRuleRestoredAtAnyTickContinuesExactly) {
    const Maze maze = mazeFile("corridor-pocket.maze");
    int plansSaved = 0, queuesSaved = 0;
    for (const char* planner : {"dyna-pi", "dyna-q", "prioritized", "dyna-q-plus"})
        for (const char* rule : {"yield", "random"})
            for (DeadlockEvents events : {DeadlockEvents::Extended, DeadlockEvents::Paper}) {
                ExperimentConfig c;
                c.robots = 3;
                c.trials = 2;
                c.maxSteps = 300;
                c.params.planner = planner;
                c.params.planningSteps = 8; // the prioritized queue is seldom empty then
                c.deadlock = rule;
                c.deadlockEvents = events;
                c.loss = 0.2;
                c.noise = 0.1;
                const std::string name =
                    std::string(planner) + " " + rule + " " + deadlockEventsName(events);
                GridExecutor whole(maze, c, 2);
                const std::vector<std::string> legs = finish(whole);
                const std::string end = writeCheckpoint(whole);
                for (long at = 1; at < whole.ticks(); at += 23) {
                    GridExecutor original(maze, c, 2);
                    std::vector<std::string> before;
                    original.onLegEnded = [&](const LegRecord& l) {
                        before.push_back(std::to_string(l.robot) + "/" + std::to_string(l.trial) +
                                         legName(l.leg) + ":" + std::to_string(l.steps) + "," +
                                         std::to_string(l.deadlocks));
                    };
                    while (original.ticks() < at)
                        original.tick();
                    const std::string saved = writeCheckpoint(original);
                    plansSaved += saved.find("\nplan robots") != std::string::npos;
                    queuesSaved += saved.find("\nsweep 0") == std::string::npos &&
                                   saved.find("\nsweep ") != std::string::npos;
                    GridExecutor restored(maze, c, 2);
                    restoreCheckpoint(restored, saved, "saved");
                    ASSERT_EQ(writeCheckpoint(restored), saved) << name << " tick " << at;
                    std::vector<std::string> after = finish(restored);
                    before.insert(before.end(), after.begin(), after.end());
                    ASSERT_EQ(before, legs) << name << " restored at tick " << at;
                    ASSERT_EQ(writeCheckpoint(restored), end) << name << " restored at tick " << at;
                }
            }
    // The yield rule's plans and the prioritized planner's queues were among what was saved.
    EXPECT_GT(plansSaved, 3);
    EXPECT_GT(queuesSaved, 10);
}

TEST(Checkpoint, TheYieldRulesMemoryAndPlanComeBackAsTheyWere) {
    const Maze maze = mazeFile("corridor-pocket.maze");
    ExperimentConfig c;
    c.robots = 3;
    GridExecutor ex(maze, c, 1);
    const auto& rule = dynamic_cast<const YieldDeadlockRule&>(ex.deadlockResolver());
    while (!rule.playingPlan() && !ex.finished())
        ex.tick();
    ASSERT_TRUE(rule.playingPlan());
    const std::string saved = writeCheckpoint(ex);
    GridExecutor restored(maze, c, 1);
    restoreCheckpoint(restored, saved, "s");
    const auto& back = dynamic_cast<const YieldDeadlockRule&>(restored.deadlockResolver());
    EXPECT_EQ(back.state(3), rule.state(3));
    EXPECT_EQ(back.plansStarted(), rule.plansStarted());
    EXPECT_TRUE(back.playingPlan());
}

TEST(Checkpoint, FormatOneAndBadRuleStateAreRefusedNamingThem) {
    const Maze maze = mazeFile("corridor-pocket.maze");
    ExperimentConfig c;
    c.robots = 3;
    c.params.planner = "prioritized";
    c.params.planningSteps = 4; // the queue keeps entries between ticks
    GridExecutor ex(maze, c, 1);
    const auto& rule = dynamic_cast<const YieldDeadlockRule&>(ex.deadlockResolver());
    while (!rule.playingPlan() && !ex.finished())
        ex.tick();
    ASSERT_TRUE(rule.playingPlan());
    const std::string good = writeCheckpoint(ex);
    GridExecutor target(maze, c, 1);
    const std::string before = writeCheckpoint(target);
    auto errorOf = [&](std::string text, const std::string& from, const std::string& to) {
        const std::size_t at = text.find(from);
        if (at == std::string::npos) return std::string("'" + from + "' not in the text");
        text.replace(at, from.size(), to);
        try {
            restoreCheckpoint(target, text, "cp");
        } catch (const CheckpointError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    const std::string v1 = errorOf(good, "coopdyna-checkpoint 2", "coopdyna-checkpoint 1");
    EXPECT_EQ(v1.substr(0, 28), "cp:1:21: format 1, written b") << v1;
    EXPECT_NE(v1.find("start the run again"), std::string::npos);
    EXPECT_EQ(errorOf(good, "deadlock yield", "deadlock random"),
              "cp:5:10: the checkpoint is of the random deadlock rule; this run has yield");
    EXPECT_NE(errorOf(good, "\nyield 2 ", "\nyield 3 ").find("robots out of order"),
              std::string::npos);
    // The plan: a robot twice, a jump over a cell, a step onto an obstacle.
    const std::size_t planAt = good.find("\nplan robots ");
    ASSERT_NE(planAt, std::string::npos);
    const std::string planLine = good.substr(planAt + 1, good.find('\n', planAt + 1) - planAt - 1);
    std::istringstream words(planLine);
    std::string w1, w2;
    int k = 0, first = 0;
    words >> w1 >> w2 >> k >> first;
    {
        std::ostringstream same;
        same << "plan robots " << k;
        for (int i = 0; i < k; ++i)
            same << " " << first;
        std::string text = planLine.substr(planLine.find(" next"));
        EXPECT_NE(errorOf(good, planLine, same.str() + text).find("twice in the plan"),
                  std::string::npos);
    }
    const std::size_t stepAt = good.find("\nstep ", planAt);
    ASSERT_NE(stepAt, std::string::npos);
    const std::string stepLine = good.substr(stepAt + 1, good.find('\n', stepAt + 1) - stepAt - 1);
    std::string far = "step";
    for (int i = 0; i < k; ++i)
        far += " 0 " + std::to_string(10 + i); // row 0, far along: not a neighbour of the start
    EXPECT_NE(errorOf(good, stepLine, far).find("plan"), std::string::npos);
    std::string wall = "step 0 1";
    for (int i = 1; i < k; ++i)
        wall += " 1 " + std::to_string(i);
    EXPECT_NE(errorOf(good, stepLine, wall).find("obstacle"), std::string::npos);
    // A sweep queue for a planner without one, and a queue out of order.
    ExperimentConfig q = c;
    q.params.planner = "dyna-pi";
    GridExecutor uniform(maze, q, 1);
    const std::size_t sweepAt = good.find("\nsweep ");
    ASSERT_NE(good.substr(sweepAt, 9), "\nsweep 0\n");
    try {
        restoreCheckpoint(uniform, good, "cp");
        ADD_FAILURE() << "a dyna-pi run took a prioritized planner's queue";
    } catch (const CheckpointError& e) {
        EXPECT_NE(std::string(e.what()).find("which has none"), std::string::npos) << e.what();
    }
    EXPECT_EQ(writeCheckpoint(target), before); // nothing changed
    EXPECT_EQ(errorOf(good, "coopdyna", "coopdyna"), "");
    EXPECT_EQ(writeCheckpoint(target), good);
}

TEST(Checkpoint, SymmetricRobotMidLegWithPendingValues) {
    ExperimentConfig c;
    c.mode = ExperimentMode::Symmetric;
    c.robots = 1;
    const Maze maze = mazeFile("dyna-maze.maze");
    GridExecutor original(maze, c, 1);
    while (original.robots()[0].agent.leg() == Leg::Forward)
        original.tick();
    for (int i = 0; i < 5; ++i)
        original.tick();
    const std::string saved = writeCheckpoint(original);
    GridExecutor restored(maze, c, 1);
    restoreCheckpoint(restored, saved, "s");
    EXPECT_EQ(restored.robots()[0].agent.leg(), Leg::Back);
    EXPECT_EQ(restored.robots()[0].agent.policy(), original.robots()[0].agent.policy());
    EXPECT_EQ(restored.robots()[0].agent.model(), original.robots()[0].agent.model());
    EXPECT_EQ(finish(restored), finish(original));
}

TEST(Checkpoint, BadTextIsRefusedWithItsPositionAndChangesNothing) {
    ExperimentConfig c;
    c.mode = ExperimentMode::Symmetric;
    c.robots = 1;
    const Maze maze = mazeFile("dyna-maze.maze");
    GridExecutor ex(maze, c, 1);
    for (int i = 0; i < 30; ++i)
        ex.tick();
    const std::string good = writeCheckpoint(ex);
    GridExecutor target(maze, c, 1);
    const std::string before = writeCheckpoint(target);
    auto errorOf = [&](const std::string& text) -> std::string {
        try {
            restoreCheckpoint(target, text, "cp");
        } catch (const CheckpointError& e) {
            return e.what();
        }
        return "";
    };
    EXPECT_EQ(errorOf(""), "cp:1:1: missing 'coopdyna-checkpoint'");
    EXPECT_EQ(errorOf(good.substr(0, good.size() / 2)).substr(0, 3), "cp:");
    std::string other = good;
    other.replace(other.find("maze 6 9"), 8, "maze 6 8");
    EXPECT_EQ(errorOf(other), "cp:2:8: the checkpoint is of a maze of another size");
    std::string nan = good;
    nan.replace(nan.find("policy ") + 7, 1, "x");
    EXPECT_NE(errorOf(nan).find("is not a finite number"), std::string::npos);
    EXPECT_NE(errorOf(good + "extra"), "");
    EXPECT_EQ(writeCheckpoint(target), before); // nothing changed
    EXPECT_EQ(errorOf(good), "");
    EXPECT_EQ(writeCheckpoint(target), good);
}

// The prioritized planner's queue (states and priorities) is part of the checkpoint: a restored
// team continues sweeping exactly as the uninterrupted one, mid-leg, with the queue non-empty.
TEST(Checkpoint, PrioritizedSweepingQueueIsSavedAndRestored) {
    ExperimentConfig c;
    c.mode = ExperimentMode::Cooperative;
    c.robots = 3;
    c.trials = 3;
    c.params.planner = "prioritized";
    c.params.planningSteps = 20; // 5 backups a step: the queue keeps a backlog
    c.params.autoGamma = true;
    const Maze maze = mazeFile("corridors.maze");
    GridExecutor original(maze, c, 2);
    for (int i = 0; i < 60; ++i)
        original.tick();
    std::size_t queued = 0;
    for (const RobotRun& r : original.robots())
        queued += queueOf(r.agent).size();
    ASSERT_GT(queued, 0u); // there is a queue to lose
    const std::string saved = writeCheckpoint(original);
    ASSERT_NE(saved.find("\nsweep "), std::string::npos);

    GridExecutor restored(maze, c, 2);
    restoreCheckpoint(restored, saved, "saved.checkpoint");
    for (std::size_t r = 0; r < original.robots().size(); ++r)
        EXPECT_EQ(queueOf(restored.robots()[r].agent), queueOf(original.robots()[r].agent));
    EXPECT_EQ(writeCheckpoint(restored), saved);
    EXPECT_EQ(finish(restored), finish(original));

    // Without its queue the restored run is another run: the line matters.
    std::string emptied = saved;
    for (std::size_t at = emptied.find("\nsweep "); at != std::string::npos;
         at = emptied.find("\nsweep ", at + 1))
        emptied.replace(at, emptied.find('\n', at + 1) - at, "\nsweep 0");
    GridExecutor withoutQueue(maze, c, 2);
    restoreCheckpoint(withoutQueue, emptied, "emptied");
    GridExecutor again(maze, c, 2);
    restoreCheckpoint(again, saved, "saved.checkpoint");
    EXPECT_NE(finish(withoutQueue), finish(again));
}

TEST(Checkpoint, ABadSweepQueueIsRefused) {
    ExperimentConfig c;
    c.mode = ExperimentMode::Symmetric;
    c.robots = 1;
    c.params.planner = "prioritized";
    const Maze maze = mazeFile("dyna-maze.maze");
    GridExecutor ex(maze, c, 1);
    for (int i = 0; i < 10; ++i)
        ex.tick();
    const std::string good = writeCheckpoint(ex);
    const std::size_t at = good.find("\nsweep ");
    ASSERT_NE(at, std::string::npos);
    auto withSweep = [&](const std::string& line) {
        std::string t = good;
        t.replace(at + 1, t.find('\n', at + 1) - at - 1, line);
        return t;
    };
    auto errorOf = [&](const std::string& text) -> std::string {
        GridExecutor target(maze, c, 1);
        try {
            restoreCheckpoint(target, text, "cp");
        } catch (const CheckpointError& e) {
            return e.what();
        }
        return "";
    };
    EXPECT_NE(errorOf(withSweep("sweep 2 3 0.5 3 0.25")).find("a cell queued twice"),
              std::string::npos);
    EXPECT_NE(errorOf(withSweep("sweep 1 3 -1")).find("a queued priority must not be negative"),
              std::string::npos);
    EXPECT_NE(errorOf(withSweep("sweep 1 54 0.5")).find("cell: 54 is outside 0..53"),
              std::string::npos);
    EXPECT_EQ(errorOf(withSweep("sweep 2 3 0.5 4 0.25")), "");
    // Format 2 always has the line: a checkpoint without it is refused.
    std::string old = good;
    old.erase(at, good.find('\n', at + 1) - at);
    EXPECT_NE(errorOf(old).find("expected 'sweep', found 'end'"), std::string::npos)
        << errorOf(old);
    // A planner without a queue has no entries.
    c.params.planner = "dyna-pi";
    EXPECT_NE(errorOf(withSweep("sweep 1 3 0.5")).find("dyna-pi planner, which has none"),
              std::string::npos);
}
