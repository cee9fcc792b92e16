// A rig run's recording (rig/RigRecording.h) with `--planning auto`: the planning that time decided
// is recorded so that the replay re-derives it, and the team rebuilt from any checkpoint goes on
// exactly as the run did (the planning shadows' streams and a running interval restored too).
#include "rig/RigRecording.h"

#include "experiment/Checkpoint.h"
#include "files/MazeFile.h"
#include "replay/RunReplay.h"
#include "rig/RigTrialSupervisor.h"
#include "rig/SimulatedRig.h"

#include <gtest/gtest.h>

using namespace coopdyna;
using namespace coopdyna::rig;

namespace {

Maze recordingMaze() {
    const MazeLoad load = loadMazeFile(QString(COOPDYNA_MAZE_DIR) + "/corridor-goal.maze");
    if (!load.maze) throw std::runtime_error(load.error);
    return *load.maze;
}

ExperimentConfig autoConfig() {
    ExperimentConfig c;
    c.mode = ExperimentMode::Cooperative;
    c.robots = 2;
    c.trials = 1;
    c.params.planningSteps = 20;
    c.planning = PlanningMode::Auto;
    c.planningCap = 4000;
    c.seed = 5;
    return c;
}

// The run on the simulated rig at 40 times real time (a control period for the planning after the
// learning), a checkpoint block due every 8 decisions.
std::string recordAutoRun(const Maze& maze, const ExperimentConfig& config) {
    RigTrialSupervisor supervisor(maze, config, ControllerParameters{}, 1);
    double now = 0;
    auto recording = RigRecording::attach(
        supervisor, 1, "{}", nullptr, [&now] { return now; },
        replay::CheckpointPolicy{8, 1L << 40, 0});
    SimulatedRig rig(maze, supervisor.homes(), {});
    const bool done = runOnSimulatedRig(rig, supervisor, 40, 3600, [&](const SimulatedRig& r) {
        now = r.time();
        recording->afterCycle(supervisor, [&r] {
            std::vector<std::optional<GroundPose>> poses;
            for (int i = 0; i < r.arena().robotCount(); ++i)
                poses.emplace_back(r.arena().robot(i).pose());
            return poses;
        });
    });
    EXPECT_TRUE(done);
    recording->atEnd(supervisor);
    return std::string(replay::kRecordingMagic) + "\n" + recording->take();
}

TEST(RigRecording, AutoPlanningIsReDerivedAndTheTeamRebuiltFromAnyCheckpointGoesOnAsTheRunDid) {
    const Maze maze = recordingMaze();
    const ExperimentConfig config = autoConfig();
    const std::string text = recordAutoRun(maze, config);
    const replay::RecordingIndex index = replay::indexRecording(text, "recording.log");
    ASSERT_EQ(index.runs.size(), 1u);
    EXPECT_NE(text.find("\ni "), std::string::npos);
    EXPECT_NE(text.find("\ns "), std::string::npos);
    EXPECT_NE(text.find("\nh 2 "), std::string::npos);
    ASSERT_GE(index.runs[0].checkpoints.size(), 3u);

    replay::RunReplay straight(index, 0, maze, config, "recording.log");
    long checked = 0;
    ASSERT_EQ(straight.verify(&checked), "");
    EXPECT_EQ(checked, static_cast<long>(index.runs[0].checkpoints.size()));

    // Forward only (never restored) against restored-and-replayed, at every decision.
    replay::RunReplay forward(index, 0, maze, config, "recording.log");
    replay::RunReplay jumping(index, 0, maze, config, "recording.log");
    const long n = forward.decisions();
    std::vector<std::string> states(static_cast<std::size_t>(n + 1));
    for (long k = 0; k <= n; ++k) {
        ASSERT_EQ(forward.seek(k), "") << k;
        states[static_cast<std::size_t>(k)] = writeCheckpoint(forward.executor());
    }
    long restored = 0;
    for (long k = n; k >= 0; k -= 3) {
        ASSERT_EQ(jumping.seek(k), "") << k;
        restored += jumping.lastSeekRestored() ? 1 : 0;
        EXPECT_EQ(writeCheckpoint(jumping.executor()), states[static_cast<std::size_t>(k)]) << k;
        // ... and from there on, through the planning intervals that follow.
        const long later = std::min(n, k + 9);
        ASSERT_EQ(jumping.seek(later), "") << later;
        EXPECT_EQ(writeCheckpoint(jumping.executor()), states[static_cast<std::size_t>(later)])
            << k << " -> " << later;
    }
    EXPECT_GT(restored, 2);
}

} // namespace
