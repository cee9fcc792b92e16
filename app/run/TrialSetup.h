// What the engine needs to start a run: the maze, the experiment settings and where to record.
#pragma once

#include "experiment/ExperimentConfig.h"
#include "experiment/GridExecutor.h"
#include "files/MazeChangeEvent.h"
#include "grid/Maze.h"

#include <QMetaType>
#include <QString>
#include <vector>

namespace coopdyna {

struct TrialSetup {
    Maze maze;
    ExperimentConfig config;
    QString recordDirectory; // the session folder; empty: do not record
};

// Why the setup cannot run, or an empty string: the config's own rules, the goal and homes, and
// a path from every home to the goal (else the leg could never end).
QString checkTrialSetup(const Maze& maze, const ExperimentConfig& config);

// The operator's edit of the world during a run (issue 29): the maze as it should be, and when.
struct MazeChangeRequest {
    Maze maze;
    MazeChangeTiming timing = MazeChangeTiming::NextDecision;
};

// A robot's claim on a cell while a run goes: it stands there, or is driving into it.
struct RobotCell {
    int robot = 1; // 1-based
    Cell cell;
    bool driving = false;
    Cell home;          // its leg's other end
    bool active = true; // it has trials to do (a finished robot only holds its cell)
};
// Why the run cannot take `next` in place of `current` now, or an empty string: only obstacles
// and the goal may change; no robot's cell (where it stands or is driving to) may become an
// obstacle, nor the goal; every robot must keep a way to the goal and to its home.
QString checkRunChange(const Maze& current, const Maze& next, const std::vector<RobotCell>& robots);

} // namespace coopdyna

Q_DECLARE_METATYPE(coopdyna::TrialSetup)
Q_DECLARE_METATYPE(coopdyna::LegRecord)
Q_DECLARE_METATYPE(coopdyna::MazeChangeRequest)
Q_DECLARE_METATYPE(coopdyna::Maze)
