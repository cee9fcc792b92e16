#include "experiment/Checkpoint.h"

#include "grid/MazeFormat.h"

#include <fstream>
#include <gtest/gtest.h>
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
    for (DeadlockRule rule : {DeadlockRule::Random}) {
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
    c.params.planner = PlannerKind::Prioritized;
    c.params.planningSteps = 20; // 5 backups a step: the queue keeps a backlog
    c.params.autoGamma = true;
    const Maze maze = mazeFile("corridors.maze");
    GridExecutor original(maze, c, 2);
    for (int i = 0; i < 60; ++i)
        original.tick();
    std::size_t queued = 0;
    for (const RobotRun& r : original.robots())
        queued += r.agent.sweepEntries().size();
    ASSERT_GT(queued, 0u); // there is a queue to lose
    const std::string saved = writeCheckpoint(original);
    ASSERT_NE(saved.find("\nsweep "), std::string::npos);

    GridExecutor restored(maze, c, 2);
    restoreCheckpoint(restored, saved, "saved.checkpoint");
    for (std::size_t r = 0; r < original.robots().size(); ++r)
        EXPECT_EQ(restored.robots()[r].agent.sweepEntries(),
                  original.robots()[r].agent.sweepEntries());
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
    c.params.planner = PlannerKind::Prioritized;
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
    // A checkpoint written before the queue was saved (no sweep line) still restores.
    std::string old = good;
    old.erase(at, good.find('\n', at + 1) - at);
    EXPECT_EQ(errorOf(old), "");
    // A planner without a queue has no entries.
    c.params.planner = PlannerKind::DynaPi;
    EXPECT_NE(errorOf(withSweep("sweep 1 3 0.5")).find("count: 1 is outside 0..0"),
              std::string::npos);
}
