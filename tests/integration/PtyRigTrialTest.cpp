#include "radio/RadioLink.h"
#include "rig/LatestPoses.h"
#include "rig/PtyRobotSimulator.h"
#include "rig/RigTrialRunner.h"
#include "rig/SimulatedRigRunner.h"
#include "support/CorridorMaze.h"

#include <QSignalSpy>
#include <QTest>
#include <chrono>
#include <gtest/gtest.h>

using namespace coopdyna;
using namespace coopdyna::rig;

// The whole hardware path but the camera: supervisor on the engine thread, the real serial worker
// on the radio thread writing to a pty, simulated robots on the far side decoding the bytes.
TEST(PtyRigTrial, ARobotCompletesATrialThroughTheSerialWorkerAndAPty) {
    const Maze maze = coopdyna::testing::corridorMaze();
    ExperimentConfig config;
    config.mode = ExperimentMode::Symmetric;
    config.robots = 1;
    config.trials = 1;
    config.params.planningSteps = 30;
    auto supervisor = std::make_unique<RigTrialSupervisor>(maze, config, ControllerParameters{}, 1);
    const std::vector<Cell> homes = supervisor->homes();

    PtyRobotSimulatorSettings simSettings;
    simSettings.timeScale = 20; // rig seconds per wall second
    simSettings.baud = 9600;
    simSettings.tickMs = 2;
    PtyRobotSimulator robots(maze, homes, {}, simSettings, 4);
    LatestPoses poses(1, 0.25);
    // The stand-in for the camera: the simulator's true poses, published as it steps.
    QObject::connect(&robots, &PtyRobotSimulator::stepped, &robots,
                     [&] { poses.publish(robots.truePoses()); });
    robots.start();

    radio::RadioLinkSettings linkSettings;
    linkSettings.portName = QString::fromStdString(robots.serialPath());
    linkSettings.baud = simSettings.baud;
    linkSettings.robots = 1;
    radio::RadioLink link(linkSettings);
    QSignalSpy connected(&link, &radio::RadioLink::connected);
    link.connectToPort();
    ASSERT_TRUE(connected.wait(3000));

    RigTrialRunnerSettings runnerSettings;
    runnerSettings.controlRate = 200; // 10 Hz in rig time
    RigTrialRunner runner(std::move(supervisor), poses, link, runnerSettings);
    QSignalSpy legs(&runner, &RigTrialRunner::legEnded);
    QSignalSpy finished(&runner, &RigTrialRunner::finished);
    runner.start();
    ASSERT_TRUE(finished.wait(60000)) << "legs so far: " << legs.count();
    ASSERT_EQ(legs.count(), 2);
    const auto forward = legs.at(0).at(0).value<LegRecord>();
    const auto back = legs.at(1).at(0).value<LegRecord>();
    EXPECT_EQ(forward.leg, Leg::Forward);
    EXPECT_EQ(back.leg, Leg::Back);
    EXPECT_GE(forward.steps, 3);
    EXPECT_GE(back.steps, 3);
    // Back home, and it did not hit anything on the way.
    const GroundPose p = robots.arena().robot(0).pose();
    EXPECT_EQ(cellAtGround(p.x, p.y, maze.cellSide()), homes[0]);
    EXPECT_TRUE(robots.arena().contacts().empty());
}

TEST(PtyRigTrial, LatestPosesGoStale) {
    LatestPoses poses(2, 0.05);
    poses.publish({GroundPose{1, 2, 0}, std::nullopt});
    auto now = poses.poses(0);
    ASSERT_TRUE(now[0]);
    EXPECT_FALSE(now[1]);
    EXPECT_DOUBLE_EQ(now[0]->y, 2);
    QTest::qWait(100);
    EXPECT_FALSE(poses.poses(0)[0]);
}

TEST(SimulatedRigRunner, RunsATrialOnTheEngineThreadAndPublishesSnapshots) {
    const Maze maze = coopdyna::testing::corridorMaze();
    ExperimentConfig config;
    config.mode = ExperimentMode::Symmetric;
    config.robots = 1;
    config.trials = 2;
    config.params.planningSteps = 30;
    auto supervisor = std::make_unique<RigTrialSupervisor>(maze, config, ControllerParameters{}, 1);
    SimulatedRigRunner runner(std::move(supervisor), {}, 500.0, 30.0);
    QSignalSpy legs(&runner, &SimulatedRigRunner::legEnded);
    QSignalSpy snapshots(&runner, &SimulatedRigRunner::snapshot);
    QSignalSpy finished(&runner, &SimulatedRigRunner::finished);
    const auto wall = std::chrono::steady_clock::now();
    runner.start();
    ASSERT_TRUE(finished.wait(30000));
    const double wallSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
    EXPECT_EQ(legs.count(), 4);
    ASSERT_GE(snapshots.count(), 1);
    const auto last = snapshots.last().at(0).value<RigSnapshot>();
    ASSERT_EQ(last.truePoses.size(), 1u);
    EXPECT_EQ(cellAtGround(last.truePoses[0].x, last.truePoses[0].y, 0.25), (Cell{0, 0}));
    // At most ~30 snapshots per wall second (plus the final one).
    EXPECT_LE(snapshots.count(), static_cast<int>(wallSeconds * 30 * 1.5) + 2);
    // Rig time ran no faster than 500 x wall time.
    EXPECT_LE(last.time, wallSeconds * 500 * 1.05 + 1);
}
