// Resuming a recorded GUI session from its checkpoint (`coopdyna --resume SESSION`): the checkpoint
// file of a session folder, and everything a resume needs, loaded and checked without changing a
// file.
#pragma once

#include "experiment/ExperimentConfig.h"
#include "experiment/GridExecutor.h"
#include "files/MazeChangeEvent.h"
#include "files/SessionRecorder.h"
#include "grid/Maze.h"

#include <QJsonObject>
#include <QString>
#include <memory>
#include <optional>
#include <vector>

namespace coopdyna {

// <session>/checkpoint.txt: files/ExperimentCheckpointFile.h's format, with the run's complete
// settings (sessionConfigJson) on its options line.
QString sessionCheckpointPath(const QString& sessionDirectory);
// The options line of a GUI session's checkpoint: "gui-session " (a grid-executor run) or
// "rig-session " (a rig run) + the percent-encoded settings.
std::string sessionCheckpointOptions(const ExperimentConfig& config,
                                     SessionKind kind = SessionKind::Grid);
// Which runner recorded the session's checkpoint (its options line); nullopt when there is no
// readable coopdyna session checkpoint (loadSessionResume then says what is wrong).
std::optional<SessionKind> sessionCheckpointKind(const QString& sessionDirectory);

// Every setting of a run, exactly (run-N-parameters.json's keys plus the planners' own); the
// parser refuses a missing or out-of-range key, naming it.
QJsonObject sessionConfigJson(const ExperimentConfig& config);
std::optional<ExperimentConfig> sessionConfigFromJson(const QJsonObject& json, QString& error);

struct SessionResume {
    QString directory;
    Maze maze;               // run-N.maze
    ExperimentConfig config; // from the checkpoint
    int run = 1;
    long csvRows = 0;     // legs.csv keeps its header and this many rows ...
    long cappedLegs = 0;  // ... of which this many were capped at the step limit
    qint64 legsBytes = 0; // ... which end here
    std::vector<LegRecord> keptLegs;
    std::unique_ptr<GridExecutor> executor; // restored from the checkpoint
    SessionKind kind = SessionKind::Grid;
    std::string
        checkpointText; // the executor's checkpoint (a rig run restores its supervisor from it)
    std::string checkpointSource; // how its errors name it
    // The run's maze changes that events.log records at or after the checkpoint's tick (grid) or
    // decision (rig), in order: the resumed run applies them again at the same points.
    std::vector<RecordedMazeChange> mazeChanges;
};

// Loads and checks `<dir>/checkpoint.txt`, `<dir>/run-N.maze` and `<dir>/legs.csv` (which must hold
// at least the rows the checkpoint counts) and restores the executor. Changes no file. On failure
// returns nullopt with `error` naming the file (FILE:LINE:COL where it can). A checkpoint of the
// other kind than `expected` (a rig session offered to the grid executor, or the reverse) is
// refused.
std::optional<SessionResume> loadSessionResume(const QString& directory, QString& error,
                                               SessionKind expected = SessionKind::Grid);

} // namespace coopdyna
