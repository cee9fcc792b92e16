// What the engine needs to start a run: the maze, the experiment settings and where to record.
#pragma once

#include "experiment/ExperimentConfig.h"
#include "experiment/GridExecutor.h"
#include "grid/Maze.h"

#include <QMetaType>
#include <QString>

namespace coopdyna {

struct TrialSetup {
    Maze maze;
    ExperimentConfig config;
    QString recordDirectory; // the session folder; empty: do not record
};

// Why the setup cannot run, or an empty string: the config's own rules, the goal and homes, and
// a path from every home to the goal (else the leg could never end).
QString checkTrialSetup(const Maze& maze, const ExperimentConfig& config);

} // namespace coopdyna

Q_DECLARE_METATYPE(coopdyna::TrialSetup)
Q_DECLARE_METATYPE(coopdyna::LegRecord)
