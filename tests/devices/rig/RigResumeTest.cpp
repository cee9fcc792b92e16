// Resuming a rig trial from its team's checkpoint: the consistency point (no drive active) and the
// hardware rule that nothing drives until every robot stands in its checkpoint cell.
#include "experiment/Checkpoint.h"
#include "files/MazeFile.h"
#include "grid/MazeChange.h"
#include "rig/RigTrialSupervisor.h"
#include "rig/SimulatedRig.h"

#include <algorithm>
#include <gtest/gtest.h>
#include <tuple>

using namespace coopdyna;
using namespace coopdyna::rig;

namespace {

Maze resumeTestMaze() {
    const MazeLoad load = loadMazeFile(QString(COOPDYNA_MAZE_DIR) + "/figure1-4x4.maze");
    if (!load.maze) throw std::runtime_error(load.error);
    return *load.maze;
}

ExperimentConfig resumeTestConfig() {
    ExperimentConfig c;
    c.mode = ExperimentMode::Cooperative;
    c.robots = 2;
    c.trials = 3;
    c.params.planningSteps = 10;
    c.seed = 11;
    return c;
}

std::vector<std::optional<GroundPose>> posesIn(const std::vector<Cell>& cells, double side) {
    std::vector<std::optional<GroundPose>> poses;
    for (const Cell c : cells)
        poses.emplace_back(cellCentre(c, side));
    return poses;
}

// The first free cell (row-major) that is neither `a` nor `b` (`b` if there is none).
Cell freeCellOtherThan(const Maze& maze, Cell a, Cell b) {
    for (int r = 0; r < maze.rows(); ++r)
        for (int c = 0; c < maze.cols(); ++c)
            if (Cell{r, c} != a && Cell{r, c} != b && !maze.isObstacle({r, c})) return {r, c};
    return b;
}

bool anyDrives(const std::vector<DriveCommand>& commands) {
    for (const DriveCommand& c : commands)
        if (!(c == DriveCommand::stop())) return true;
    return false;
}

// Runs a rig trial on the simulated rig until `legs` legs have ended and no drive is active; the
// team's checkpoint then.
std::string checkpointAfterLegs(const Maze& maze, int legs) {
    RigTrialSupervisor supervisor(maze, resumeTestConfig(), {}, 1);
    SimulatedRig rig(maze, supervisor.homes(), {});
    int ended = 0;
    supervisor.onLegEnded = [&](const LegRecord&) { ++ended; };
    std::string text;
    SimulatedRigLoop loop(rig, supervisor);
    loop.runUntil(3600, [&](const SimulatedRig&) {
        if (text.empty() && ended >= legs && supervisor.betweenSteps())
            text = writeCheckpoint(supervisor.team());
    });
    return text;
}

} // namespace

TEST(RigResume, ACheckpointBetweenStepsRestoresIntoAFreshSupervisorExactly) {
    const Maze maze = resumeTestMaze();
    RigTrialSupervisor supervisor(maze, resumeTestConfig(), {}, 1);
    SimulatedRig rig(maze, supervisor.homes(), {});
    // Before the first decision the supervisor is between steps; while a robot drives it is not.
    EXPECT_TRUE(supervisor.betweenSteps());
    const double side = maze.cellSide();
    bool drove = false;
    for (int i = 0; i < 50 && !drove; ++i)
        drove = anyDrives(supervisor.update(i * 0.05,
                                            posesIn({supervisor.robots()[0].agent.position(),
                                                     supervisor.robots()[1].agent.position()},
                                                    side),
                                            true));
    ASSERT_TRUE(drove);
    EXPECT_FALSE(supervisor.betweenSteps());

    const std::string text = checkpointAfterLegs(maze, 2);
    ASSERT_FALSE(text.empty());
    RigTrialSupervisor resumed(maze, resumeTestConfig(), {}, 1);
    resumed.restore(text, "test", false);
    EXPECT_EQ(writeCheckpoint(resumed.team()), text);
    EXPECT_GT(resumed.ticks(), 0);
    EXPECT_TRUE(resumed.betweenSteps());
}

TEST(RigResume, ABadCheckpointIsRefusedAndChangesNothing) {
    const Maze maze = resumeTestMaze();
    RigTrialSupervisor supervisor(maze, resumeTestConfig(), {}, 1);
    const std::string before = writeCheckpoint(supervisor.team());
    EXPECT_THROW(supervisor.restore("not a checkpoint\n", "bad.txt", true), CheckpointError);
    EXPECT_EQ(writeCheckpoint(supervisor.team()), before);
    EXPECT_FALSE(supervisor.awaitingPlacement());
}

TEST(RigResume, HardwareResumeDrivesNoRobotUntilEveryRobotIsInItsCheckpointCell) {
    const Maze maze = resumeTestMaze();
    const std::string text = checkpointAfterLegs(maze, 1);
    ASSERT_FALSE(text.empty());
    RigTrialSupervisor supervisor(maze, resumeTestConfig(), {}, 1);
    supervisor.restore(text, "checkpoint.txt", true);
    ASSERT_TRUE(supervisor.awaitingPlacement());
    const double side = maze.cellSide();
    const Cell want0 = supervisor.robots()[0].agent.position();
    const Cell want1 = supervisor.robots()[1].agent.position();
    const long ticks = supervisor.ticks();

    // Robot 2 stands one cell off (any free cell other than its own); robot 1 is right.
    const Cell wrong = freeCellOtherThan(maze, want0, want1);
    for (int i = 0; i < 20; ++i) {
        const auto commands = supervisor.update(i * 0.05, posesIn({want0, wrong}, side), true);
        EXPECT_FALSE(anyDrives(commands));
    }
    EXPECT_EQ(supervisor.pause(), PauseCause::Placement);
    EXPECT_EQ(supervisor.ticks(), ticks); // no decision either
    ASSERT_EQ(supervisor.misplaced().size(), 1u);
    const auto cell = [](Cell c) { // (row, column)
        return "(" + std::to_string(c.row) + ", " + std::to_string(c.col) + ")";
    };
    EXPECT_EQ(supervisor.misplaced()[0],
              "robot 2 is in " + cell(wrong) + "; place it in " + cell(want1));
    EXPECT_NE(supervisor.pauseReason().find("robot 2 is in"), std::string::npos);

    // An unseen robot is out of place too.
    EXPECT_FALSE(anyDrives(supervisor.update(1.1, {cellCentre(want0, side), std::nullopt}, true)));
    ASSERT_EQ(supervisor.misplaced().size(), 1u);
    EXPECT_EQ(supervisor.misplaced()[0], "robot 2 is not seen; place it in " + cell(want1));

    // Both in place: the hold ends and the trial goes on.
    bool drove = false;
    for (int i = 0; i < 20 && !drove; ++i)
        drove = anyDrives(supervisor.update(1.2 + i * 0.05, posesIn({want0, want1}, side), true));
    EXPECT_TRUE(drove);
    EXPECT_FALSE(supervisor.awaitingPlacement());
    EXPECT_EQ(supervisor.pause(), PauseCause::None);
}

// The point of checkpointing only between steps: a trial resumed from such a checkpoint, its robots
// put at the centres of their checkpoint cells, ends each later leg as the uninterrupted trial
// does.
TEST(RigResume, ATrialResumedFromACheckpointEndsItsLegsAsTheUninterruptedTrial) {
    const Maze maze = resumeTestMaze();
    const auto key = [](const LegRecord& l) {
        return std::make_tuple(l.robot, l.trial, int(l.leg), l.steps, l.deadlocks);
    };
    std::vector<std::tuple<int, int, int, int, int>> whole, resumed;
    {
        RigTrialSupervisor supervisor(maze, resumeTestConfig(), {}, 1);
        SimulatedRig rig(maze, supervisor.homes(), {});
        supervisor.onLegEnded = [&](const LegRecord& l) { whole.push_back(key(l)); };
        ASSERT_TRUE(runOnSimulatedRig(rig, supervisor, 0, 3600));
    }
    // Interrupted after 3 legs, at the first moment no robot drives.
    std::string text;
    {
        RigTrialSupervisor supervisor(maze, resumeTestConfig(), {}, 1);
        SimulatedRig rig(maze, supervisor.homes(), {});
        supervisor.onLegEnded = [&](const LegRecord& l) {
            if (text.empty()) resumed.push_back(key(l));
        };
        SimulatedRigLoop loop(rig, supervisor);
        loop.runUntil(3600, [&](const SimulatedRig&) {
            if (text.empty() && resumed.size() >= 3 && supervisor.betweenSteps())
                text = writeCheckpoint(supervisor.team());
        });
    }
    ASSERT_FALSE(text.empty());
    const std::size_t before = resumed.size();
    RigTrialSupervisor supervisor(maze, resumeTestConfig(), {}, 1);
    supervisor.restore(text, "checkpoint", false);
    std::vector<Cell> cells;
    for (const RobotRun& r : supervisor.robots())
        cells.push_back(r.agent.position());
    SimulatedRigSettings other;
    other.seed = 99; // other headings: the arrivals come in another order
    SimulatedRig rig(maze, cells, other);
    supervisor.onLegEnded = [&](const LegRecord& l) { resumed.push_back(key(l)); };
    ASSERT_TRUE(runOnSimulatedRig(rig, supervisor, 0, 3600));
    EXPECT_GT(resumed.size(), before);
    std::sort(whole.begin(), whole.end());
    std::sort(resumed.begin(), resumed.end());
    EXPECT_EQ(resumed, whole);
}

// A live pause is a resume too: while the link was down, robot 2 was carried to another cell (or a
// restarted simulator put it back home). When the link comes back, no robot drives and no decision
// is taken until it stands where its agent believes; both causes are listed while they hold.
TEST(RigResume, AfterALinkOutageARobotOutOfItsCellIsHeldUntilPlacedBack) {
    const Maze maze = resumeTestMaze();
    RigTrialSupervisor supervisor(maze, resumeTestConfig(), {}, 1);
    const double side = maze.cellSide();
    const Cell want0 = supervisor.robots()[0].agent.position();
    const Cell want1 = supervisor.robots()[1].agent.position();
    // Running, then the link goes: only stop commands, the link named.
    EXPECT_FALSE(anyDrives(supervisor.update(0.0, posesIn({want0, want1}, side), false)));
    EXPECT_EQ(supervisor.pause(), PauseCause::LinkLost);
    ASSERT_EQ(supervisor.causes(), std::vector<PauseCause>{PauseCause::LinkLost});
    // Link lost and robot 1 unseen together: both listed, the link first.
    supervisor.update(0.05, {std::nullopt, cellCentre(want1, side)}, false);
    EXPECT_EQ(supervisor.causes(),
              (std::vector<PauseCause>{PauseCause::LinkLost, PauseCause::TrackingLost}));
    Cell wrong = want1;
    for (int r = 0; r < maze.rows() && wrong == want1; ++r)
        for (int c = 0; c < maze.cols() && wrong == want1; ++c)
            if (Cell{r, c} != want1 && Cell{r, c} != want0 && !maze.isObstacle({r, c}))
                wrong = {r, c};
    const long ticks = supervisor.ticks();
    for (int i = 0; i < 10; ++i)
        EXPECT_FALSE(
            anyDrives(supervisor.update(0.1 + i * 0.05, posesIn({want0, wrong}, side), true)));
    EXPECT_EQ(supervisor.pause(), PauseCause::Placement);
    EXPECT_TRUE(supervisor.placementAfterOutage());
    EXPECT_EQ(supervisor.ticks(), ticks);
    ASSERT_EQ(supervisor.misplaced().size(), 1u);
    EXPECT_NE(supervisor.misplaced()[0].find("robot 2 is in"), std::string::npos);
    bool drove = false;
    for (int i = 0; i < 20 && !drove; ++i)
        drove = anyDrives(supervisor.update(1 + i * 0.05, posesIn({want0, want1}, side), true));
    EXPECT_TRUE(drove);
    EXPECT_FALSE(supervisor.awaitingPlacement());
    EXPECT_TRUE(supervisor.causes().empty());
}

// An outage that ends with every robot where its agent believes (or mid-drive, in its target cell)
// needs no placement: the trial goes straight on.
TEST(RigResume, AfterAnOutageRobotsInTheirCellsOrTargetsDriveOnAtOnce) {
    const Maze maze = resumeTestMaze();
    RigTrialSupervisor supervisor(maze, resumeTestConfig(), {}, 1);
    const double side = maze.cellSide();
    std::vector<Cell> at{supervisor.robots()[0].agent.position(),
                         supervisor.robots()[1].agent.position()};
    bool drove = false;
    for (int i = 0; i < 20 && !drove; ++i)
        drove = anyDrives(supervisor.update(i * 0.05, posesIn(at, side), true));
    ASSERT_TRUE(drove);
    ASSERT_FALSE(supervisor.betweenSteps());
    // Tracking lost mid-drive; the robots come back seen in the cells their agents believe (a
    // drive's agent moves on arrival, so mid-drive that is the cell the robot left).
    supervisor.update(2.0, {std::nullopt, std::nullopt}, true);
    EXPECT_EQ(supervisor.pause(), PauseCause::TrackingLost);
    supervisor.update(2.05, posesIn(at, side), true);
    EXPECT_EQ(supervisor.pause(), PauseCause::None);
    EXPECT_FALSE(supervisor.awaitingPlacement());
}

// Recovery in place (issue 27): during a placement hold the operator accepts where the camera sees
// the robots; each agent goes on from its tracked cell, the hold ends; an unseen robot, or one
// seen on an obstacle, is refused naming it and nothing changes.
TEST(RigResume, AcceptingTrackedCellsLetsEachAgentGoOnFromWhereItsRobotIs) {
    const Maze maze = resumeTestMaze();
    const std::string text = checkpointAfterLegs(maze, 1);
    ASSERT_FALSE(text.empty());
    RigTrialSupervisor supervisor(maze, resumeTestConfig(), {}, 1);
    supervisor.restore(text, "checkpoint.txt", true);
    ASSERT_TRUE(supervisor.awaitingPlacement());
    const double side = maze.cellSide();
    const Cell want0 = supervisor.robots()[0].agent.position();
    const Cell want1 = supervisor.robots()[1].agent.position();
    // Robot 2 stands in another free cell.
    const Cell elsewhere = freeCellOtherThan(maze, want0, want1);
    ASSERT_NE(elsewhere, want1);
    EXPECT_THROW(supervisor.acceptTrackedCells(), std::invalid_argument); // nothing seen yet
    supervisor.update(1.0, {cellCentre(want0, side), std::nullopt}, true);
    try {
        supervisor.acceptTrackedCells();
        ADD_FAILURE() << "an unseen robot was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("robot 2 is not seen"), std::string::npos);
    }
    EXPECT_TRUE(supervisor.awaitingPlacement());
    EXPECT_EQ(supervisor.robots()[1].agent.position(), want1);
    supervisor.update(1.1, posesIn({want0, elsewhere}, side), true);
    ASSERT_EQ(supervisor.pause(), PauseCause::Placement);
    const std::vector<std::string> moved = supervisor.acceptTrackedCells();
    ASSERT_EQ(moved.size(), 1u);
    EXPECT_EQ(moved[0], "robot 2: " + cellText(want1) + " -> " + cellText(elsewhere));
    EXPECT_FALSE(supervisor.awaitingPlacement());
    EXPECT_EQ(supervisor.robots()[1].agent.position(), elsewhere);
    EXPECT_EQ(supervisor.robots()[1].agent.model().knowledge(elsewhere), CellKnowledge::Free);
    // The next cycle decides again: the hold is over.
    const long ticks = supervisor.ticks();
    supervisor.update(1.2, posesIn({want0, elsewhere}, side), true);
    EXPECT_EQ(supervisor.pause(), PauseCause::None);
    EXPECT_EQ(supervisor.ticks(), ticks + 1);
}
