// Tests of the replay window: a session folder recorded as the station records it (each run's maze
// and parameters, legs.csv, events.log, recording.log) from a grid run, with what the run was after
// every decision to check the window against (needs the devices layer linked).
#pragma once

#include "experiment/ExperimentConfig.h"
#include "experiment/GridExecutor.h"
#include "files/MazeFile.h"
#include "files/RecordingFile.h"
#include "files/SessionRecorder.h"
#include "replay/RunRecording.h"
#include "support/ShippedMaze.h"

#include <QString>
#include <QtGlobal>
#include <vector>

namespace coopdyna::testing {

// Each robot's cell and trial after a decision.
struct RobotsAt {
    std::vector<Cell> cells;
    std::vector<int> trials;
};

struct RecordedLeg {
    long decision = 0; // the decision after which it had ended
    LegRecord leg;
};

struct RecordedReplayRun {
    std::vector<RobotsAt> at; // [k]: after decision k (0: the start)
    std::vector<RecordedLeg> legs;
    long mazeChangedAfter = -1; // the decision after which the world changed (-1: never)
};

struct ReplayRunSpec {
    int run = 1;
    unsigned long long seed = 11;
    int trials = 3;
    long changeMazeAfter = -1; // an operator's edit (a wall on a free cell) after this decision
    long pauseAfter = -1;      // an operator's pause recorded in events.log after this decision
};

inline ExperimentConfig replayTestConfig(const ReplayRunSpec& spec) {
    ExperimentConfig config;
    config.mode = ExperimentMode::Cooperative;
    config.robots = 2;
    config.trials = spec.trials;
    config.params.planningSteps = 20;
    config.seed = spec.seed;
    return config;
}

// Records run `spec.run` of paper-two-robots.maze into `dir` (a decision every half second of the
// recording's clock), appending to what the folder holds.
inline RecordedReplayRun recordReplayRun(const QString& dir, const QString& mazeFile,
                                         const ReplayRunSpec& spec) {
    const Maze maze = mazeOrFail(mazeFile);
    const ExperimentConfig config = replayTestConfig(spec);
    SessionRecorder recorder(dir);
    if (!recorder.beginRun(spec.run, maze, config).isEmpty()) qFatal("cannot record");
    GridExecutor ex(maze, config, spec.run);
    double t = 0;
    replay::RunRecording recording(spec.run, false, recordingConfigJson(config),
                                   replay::CheckpointPolicy{20, 1L << 40, 0}, [&t] { return t; });
    ex.setObserver(&recording.observer());
    RecordedReplayRun out;
    ex.onLegEnded = [&](const LegRecord& leg) {
        out.legs.push_back({ex.ticks(), leg});
        if (!recorder.recordLeg(leg).isEmpty()) qFatal("cannot write legs.csv");
    };
    const auto now = [&] {
        RobotsAt a;
        for (const RobotRun& r : ex.robots()) {
            a.cells.push_back(r.agent.position());
            a.trials.push_back(r.trial);
        }
        return a;
    };
    out.at.push_back(now());
    while (!ex.finished()) {
        if (ex.ticks() == spec.changeMazeAfter) {
            // A wall on the first free cell that leaves every robot its way (GridExecutor's check).
            Maze next = ex.maze();
            for (int i = 0; i < next.shape().cellCount(); ++i) {
                Maze trial = next;
                trial.setObstacle(next.shape().cellAt(i), true);
                if (!next.isObstacle(next.shape().cellAt(i)) && !ex.changeProblem(trial)) {
                    next = trial;
                    break;
                }
            }
            ex.changeMaze(next);
            out.mazeChangedAfter = ex.ticks();
        }
        if (ex.ticks() == spec.pauseAfter)
            recorder.recordEvent(sessionEvent(SessionEventType::Paused, RunCause::OperatorPause,
                                              QStringLiteral("paused at tick %1").arg(ex.ticks()))
                                     .with("tick", ex.ticks()));
        t += 0.5;
        ex.tick();
        recording.betweenDecisions(ex);
        out.at.push_back(now());
    }
    recording.checkpointNow(ex);
    if (!recorder.appendRecording(recording.take()).isEmpty()) qFatal("cannot write");
    return out;
}

} // namespace coopdyna::testing
