#include "files/MazeFile.h"
#include "rig/CameraPoseSource.h"
#include "rig/RigTrialSupervisor.h"
#include "rig/SimulatedRig.h"

#include <gtest/gtest.h>

using namespace coopdyna;
using namespace coopdyna::rig;

namespace {

Maze loadMaze(const char* name) {
    const MazeLoad load = loadMazeFile(QString(COOPDYNA_MAZE_DIR) + "/" + name);
    if (!load.maze) throw std::runtime_error(load.error);
    return *load.maze;
}

ExperimentConfig cooperative(int robots, int trials) {
    ExperimentConfig c;
    c.mode = robots > 1 ? ExperimentMode::Cooperative : ExperimentMode::Symmetric;
    c.robots = robots;
    c.trials = trials;
    c.params.planningSteps = 30;
    c.seed = 3;
    return c;
}

} // namespace

TEST(RigTrialSupervisor, OneRobotCompletesASymmetricTrialByDriving) {
    const Maze maze = loadMaze("figure1-4x4.maze");
    RigTrialSupervisor supervisor(maze, cooperative(1, 1), {}, 1);
    SimulatedRig rig(maze, supervisor.homes(), {});
    std::vector<LegRecord> legs;
    supervisor.onLegEnded = [&](const LegRecord& l) { legs.push_back(l); };
    int moves = 0;
    supervisor.onTrace = [&](const TraceRecord& t) {
        if (t.to != t.from) {
            ++moves;
            // The robot really is in the cell the step ended in.
            const GroundPose p = rig.arena().robot(0).pose();
            EXPECT_EQ(cellAtGround(p.x, p.y, maze.cellSide()), t.to);
        }
    };
    ASSERT_TRUE(runOnSimulatedRig(rig, supervisor, 0, 3600));
    ASSERT_EQ(legs.size(), 2u);
    EXPECT_EQ(legs[0].leg, Leg::Forward);
    EXPECT_EQ(legs[1].leg, Leg::Back);
    EXPECT_GE(legs[0].steps, 6); // at least the shortest path
    EXPECT_GT(moves, 12);
    EXPECT_TRUE(rig.arena().contacts().empty());
    // Parked at home.
    const GroundPose p = rig.arena().robot(0).pose();
    EXPECT_EQ(cellAtGround(p.x, p.y, maze.cellSide()), supervisor.homes()[0]);
}

TEST(RigTrialSupervisor, LostTrackingOrLinkStopsTheRobotsAndPausesUntilBothAreBack) {
    const Maze maze = loadMaze("figure1-4x4.maze");
    RigTrialSupervisor supervisor(maze, cooperative(1, 1), {}, 1);
    SimulatedRig rig(maze, supervisor.homes(), {});
    std::vector<PauseCause> pauses;
    supervisor.onPauseChanged = [&](PauseCause c) { pauses.push_back(c); };
    // Run until the robot is driving, then hide it from the tracker.
    runOnSimulatedRig(rig, supervisor, 0, 2.0);
    rig.groundTruth()->setHidden(0, true);
    runOnSimulatedRig(rig, supervisor, 0, 3.0);
    EXPECT_EQ(supervisor.pause(), PauseCause::TrackingLost);
    const GroundPose held = rig.arena().robot(0).pose();
    runOnSimulatedRig(rig, supervisor, 0, 5.0);
    EXPECT_NEAR(rig.arena().robot(0).pose().x, held.x, 1e-3); // stopped by the stop commands
    EXPECT_NEAR(rig.arena().robot(0).pose().y, held.y, 1e-3);
    rig.groundTruth()->setHidden(0, false);
    rig.setLinkCut(true);
    runOnSimulatedRig(rig, supervisor, 0, 6.0);
    EXPECT_EQ(supervisor.pause(), PauseCause::LinkLost);
    rig.setLinkCut(false);
    ASSERT_TRUE(runOnSimulatedRig(rig, supervisor, 0, 3600));
    EXPECT_EQ(pauses, (std::vector<PauseCause>{PauseCause::TrackingLost, PauseCause::LinkLost,
                                               PauseCause::None}));
}

TEST(RigTrialSupervisor, TwoRobotsShareTheArenaWithoutEverSharingACell) {
    const Maze maze = loadMaze("paper-two-robots.maze");
    RigTrialSupervisor supervisor(maze, cooperative(2, 1), {}, 1);
    SimulatedRig rig(maze, supervisor.homes(), {});
    int legs = 0;
    supervisor.onLegEnded = [&](const LegRecord&) { ++legs; };
    long shared = 0;
    ASSERT_TRUE(runOnSimulatedRig(rig, supervisor, 0, 7200, [&](const SimulatedRig& r) {
        const GroundPose a = r.arena().robot(0).pose(), b = r.arena().robot(1).pose();
        shared += cellAtGround(a.x, a.y, 0.25) == cellAtGround(b.x, b.y, 0.25);
    }));
    EXPECT_EQ(legs, 2 * 2);
    EXPECT_EQ(shared, 0);
    for (const auto& c : rig.arena().contacts())
        EXPECT_NE(c.kind, sim::ContactKind::Robot);
}

TEST(RigTrialSupervisor, EmergencyStopHoldsEveryRobotUntilReleased) {
    const Maze maze = loadMaze("figure1-4x4.maze");
    RigTrialSupervisor supervisor(maze, cooperative(1, 1), {}, 1);
    SimulatedRig rig(maze, supervisor.homes(), {});
    std::vector<PauseCause> pauses;
    supervisor.onPauseChanged = [&](PauseCause c) { pauses.push_back(c); };
    runOnSimulatedRig(rig, supervisor, 0, 2.0);
    supervisor.setEmergencyStop(true);
    rig.groundTruth()->setHidden(0, true); // a second cause meanwhile: the stop still wins
    runOnSimulatedRig(rig, supervisor, 0, 3.0);
    const GroundPose held = rig.arena().robot(0).pose();
    runOnSimulatedRig(rig, supervisor, 0, 6.0);
    EXPECT_EQ(supervisor.pause(), PauseCause::EmergencyStop);
    EXPECT_NEAR(rig.arena().robot(0).pose().x, held.x, 1e-3);
    EXPECT_NEAR(rig.arena().robot(0).pose().y, held.y, 1e-3);
    rig.groundTruth()->setHidden(0, false);
    supervisor.setEmergencyStop(false);
    ASSERT_TRUE(runOnSimulatedRig(rig, supervisor, 0, 3600));
    EXPECT_EQ(pauses, (std::vector<PauseCause>{PauseCause::EmergencyStop, PauseCause::None}));
}

TEST(RigTrialSupervisor, ClassicDynaIsRefusedOnTheRig) {
    ExperimentConfig c = cooperative(1, 1);
    c.mode = ExperimentMode::Dyna;
    EXPECT_THROW(RigTrialSupervisor(loadMaze("figure1-4x4.maze"), c, {}, 1), std::invalid_argument);
}

TEST(SimulatedCameraPoseSource, TracksTheSimulatedRobotsThroughTheCamera) {
    const Maze maze = loadMaze("paper-two-robots.maze");
    SimulatedRig rig(maze, robotHomes(maze, 2), {});
    SimulatedCameraOptions camera;
    camera.width = 640;
    camera.height = 480;
    auto source = std::make_unique<SimulatedCameraPoseSource>(rig.arena(),
                                                              defaultRobotMarkerConfig(), camera);
    const auto poses = source->poses(0.0);
    ASSERT_EQ(poses.size(), 2u);
    for (int r = 0; r < 2; ++r) {
        ASSERT_TRUE(poses[static_cast<std::size_t>(r)]) << r;
        const GroundPose truth = rig.arena().robot(r).pose();
        EXPECT_NEAR(poses[static_cast<std::size_t>(r)]->x, truth.x, 0.01);
        EXPECT_NEAR(poses[static_cast<std::size_t>(r)]->y, truth.y, 0.01);
        EXPECT_NEAR(wrapAngle(poses[static_cast<std::size_t>(r)]->heading - truth.heading), 0.0,
                    0.15);
    }
    EXPECT_THROW(SimulatedCameraPoseSource(SimulatedRig(maze, robotHomes(maze, 3), {}).arena(),
                                           defaultRobotMarkerConfig(), camera),
                 std::invalid_argument);
}

TEST(RigTrialSupervisor, OneRobotCompletesATrialWithPosesFromTheSimulatedCamera) {
    const Maze maze = loadMaze("figure1-4x4.maze");
    RigTrialSupervisor supervisor(maze, cooperative(1, 1), {}, 1);
    SimulatedRigSettings settings;
    settings.trackingRate = 10; // the paper tracked at about 5 Hz
    SimulatedRig rig(maze, supervisor.homes(), settings);
    SimulatedCameraOptions camera;
    camera.width = 640;
    camera.height = 480;
    rig.setPoseSource(std::make_unique<SimulatedCameraPoseSource>(
        rig.arena(), defaultRobotMarkerConfig(), camera));
    int legs = 0;
    supervisor.onLegEnded = [&](const LegRecord&) { ++legs; };
    ASSERT_TRUE(runOnSimulatedRig(rig, supervisor, 0, 3600));
    EXPECT_EQ(legs, 2);
    EXPECT_TRUE(rig.arena().contacts().empty());
    EXPECT_EQ(supervisor.pause(), PauseCause::None);
}

// The rig learns each step when the last drive has arrived, in robot order, as a grid executor
// tick does: so a rig run and a grid run of one seed end the same legs until a robot parks (from
// then on the parked robot is an obstacle on the rig and gone from the grid), whatever order the
// drives arrive in (other physics seeds: other headings, other arrival orders).
TEST(RigTrialSupervisor, TheRigLearnsWhatTheGridExecutorLearnsWhateverOrderTheDrivesArriveIn) {
    const Maze maze = loadMaze("figure1-4x4.maze");
    ExperimentConfig c = cooperative(3, 3);
    c.params.planningSteps = 10;
    c.seed = 12;
    const auto key = [](const LegRecord& l) {
        return std::make_tuple(l.robot, l.trial, int(l.leg), l.steps, l.deadlocks, l.forced);
    };
    std::vector<std::tuple<int, int, int, int, int, int>> grid;
    std::size_t beforeParking = 0;
    {
        GridExecutor executor(maze, c, 1);
        executor.onLegEnded = [&](const LegRecord& l) {
            grid.push_back(key(l));
            if (beforeParking == 0 && l.trial == c.trials && l.leg == Leg::Back)
                beforeParking = grid.size(); // this robot parks now
        };
        executor.runToEnd();
    }
    ASSERT_GT(beforeParking, 6u);
    for (std::uint64_t physicsSeed : {1u, 99u, 7u}) {
        RigTrialSupervisor supervisor(maze, c, {}, 1);
        SimulatedRigSettings settings;
        settings.seed = physicsSeed;
        SimulatedRig rig(maze, supervisor.homes(), settings);
        std::vector<std::tuple<int, int, int, int, int, int>> legs;
        supervisor.onLegEnded = [&](const LegRecord& l) { legs.push_back(key(l)); };
        ASSERT_TRUE(runOnSimulatedRig(rig, supervisor, 0, 3600));
        ASSERT_GE(legs.size(), beforeParking);
        legs.resize(beforeParking);
        EXPECT_EQ(legs, std::vector(grid.begin(), grid.begin() + long(beforeParking)))
            << "physics seed " << physicsSeed;
    }
}

// A parked robot in a cell the others know free (here robot 2 at its home (0,1), the way to robot
// 1's home (0,0)) is learned as the obstacle it is: robot 1 finds the way round. Before, its map
// kept the cell free, planning undid every bump, and without the revisit rule the leg never ended
// (figure1-4x4, 2 robots, seed 12, K = 10: the last back leg ran into the 100000-step cap).
TEST(RigTrialSupervisor, ARobotWhoseWayHomeAParkedRobotBlocksFindsTheWayRound) {
    const Maze maze = loadMaze("figure1-4x4.maze");
    ExperimentConfig c = cooperative(2, 3);
    c.params.planningSteps = 10;
    c.params.revisitScale = 0; // no help from the revisit rule
    c.seed = 12;
    c.maxSteps = 2000;
    RigTrialSupervisor supervisor(maze, c, {}, 1);
    ASSERT_EQ(supervisor.homes()[1], (Cell{0, 1}));
    SimulatedRig rig(maze, supervisor.homes(), {});
    std::vector<LegRecord> legs;
    supervisor.onLegEnded = [&](const LegRecord& l) { legs.push_back(l); };
    ASSERT_TRUE(runOnSimulatedRig(rig, supervisor, 0, 36000));
    ASSERT_EQ(legs.size(), 12u);
    // Robot 2 parked first, robot 1's last back leg had it in the way.
    EXPECT_EQ(legs.back().robot, 1);
    EXPECT_EQ(legs.back().leg, Leg::Back);
    for (const LegRecord& l : legs)
        EXPECT_FALSE(l.capped) << "robot " << l.robot << " trial " << l.trial;
    EXPECT_EQ(supervisor.team().robots()[0].agent.model().knowledge(Cell{0, 1}),
              CellKnowledge::Obstacle);
}
