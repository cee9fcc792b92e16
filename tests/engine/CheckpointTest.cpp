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
