#include "simulation/SimulatedArena.h"

#include "radio/RadioFrameCodec.h"

#include <gtest/gtest.h>

using namespace coopdyna;
using namespace coopdyna::sim;

namespace {

Maze openMaze() {
    Maze m(4, 4, 0.25);
    m.setObstacle({1, 2}, true);
    m.setGoal({3, 3});
    return m;
}

void send(SimulatedArena& arena, const std::vector<DriveCommand>& team) {
    for (const auto& f : radio::encodeTeam(team))
        arena.receive(f);
}

} // namespace

TEST(SimulatedArena, RobotDrivesOnlyWhileFramesArriveThenTheWatchdogStopsIt) {
    RobotPhysics physics;
    physics.speedNoise = 0;
    SimulatedArena arena(openMaze(), physics, {cellCentre({0, 0}, 0.25)}, 1);
    arena.step(0.1);
    EXPECT_DOUBLE_EQ(arena.robot(0).pose().x, 0.125); // no frame yet: no motion
    send(arena, {{true, 0.0}});
    EXPECT_EQ(arena.commandsDecoded(0), 1);
    for (int i = 0; i < 200; ++i)
        arena.step(0.001); // 0.2 s of drive
    const double moved = arena.robot(0).pose().x - 0.125;
    EXPECT_GT(moved, 0.01);
    for (int i = 0; i < 400; ++i)
        arena.step(0.001); // 0.6 s after the frame: watchdog tripped
    EXPECT_TRUE(arena.robot(0).watchdogTripped(arena.time()));
    for (int i = 0; i < 500; ++i)
        arena.step(0.001); // the motors spin down (first-order lag)
    const double x = arena.robot(0).pose().x;
    for (int i = 0; i < 500; ++i)
        arena.step(0.001);
    EXPECT_NEAR(arena.robot(0).pose().x, x, 1e-6);
    EXPECT_LT(arena.robot(0).pose().x - 0.125, 0.5 * physics.topSpeed * 0.6 + 0.01);
}

TEST(SimulatedArena, ACorruptedFrameIsIgnoredByTheRobot) {
    SimulatedArena arena(openMaze(), {}, {cellCentre({0, 0}, 0.25)}, 1);
    auto frame = radio::encodeTeam(std::vector<DriveCommand>{{true, 0.0}})[0];
    frame[1] ^= 0x04;
    arena.receive(frame);
    EXPECT_EQ(arena.commandsDecoded(0), 0);
    EXPECT_TRUE(arena.robot(0).watchdogTripped(arena.time()));
}

TEST(SimulatedArena, ContactWithAnObstacleCellIsReportedOnceAndStopsTheRobot) {
    RobotPhysics physics;
    SimulatedArena arena(openMaze(), physics, {cellCentre({1, 1}, 0.25)}, 2); // obstacle at (1,2)
    for (int i = 0; i < 3000; ++i) {
        if (i % 100 == 0) send(arena, {{true, 0.0}});
        arena.step(0.001);
    }
    ASSERT_EQ(arena.contacts().size(), 1u);
    EXPECT_EQ(arena.contacts()[0].kind, ContactKind::Obstacle);
    EXPECT_LE(arena.robot(0).pose().x, 0.5 - physics.bodyRadius + 1e-9);
}

TEST(SimulatedArena, WallsAndRobotsAreContactsToo) {
    RobotPhysics physics;
    GroundPose a = cellCentre({3, 0}, 0.25);
    a.heading = M_PI; // facing the left wall
    GroundPose b = cellCentre({3, 1}, 0.25);
    GroundPose c = cellCentre({3, 2}, 0.25);
    c.heading = M_PI; // c drives into b
    SimulatedArena arena(openMaze(), physics, {a, b, c}, 3);
    for (int i = 0; i < 3000; ++i) {
        if (i % 100 == 0) send(arena, {{true, 0.0}, {false, 0.0}, {true, 0.0}});
        arena.step(0.001);
    }
    bool wall = false, robot = false;
    for (const ContactEvent& e : arena.contacts()) {
        wall |= e.robot == 0 && e.kind == ContactKind::Wall;
        robot |= e.robot == 2 && e.kind == ContactKind::Robot && e.other == 1;
    }
    EXPECT_TRUE(wall);
    EXPECT_TRUE(robot);
    EXPECT_GE(arena.robot(0).pose().x, physics.bodyRadius - 1e-9);
}

TEST(SimulatedArena, SameSeedSameMotion) {
    auto run = [](std::uint64_t seed) {
        SimulatedArena arena(openMaze(), {}, {cellCentre({0, 0}, 0.25)}, seed);
        for (int i = 0; i < 1000; ++i) {
            if (i % 50 == 0) send(arena, {{true, 0.1}});
            arena.step(0.001);
        }
        return arena.robot(0).pose();
    };
    EXPECT_EQ(run(4).x, run(4).x);
    EXPECT_NE(run(4).y, run(5).y);
}
