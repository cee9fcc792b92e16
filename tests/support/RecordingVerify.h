// Tests of the layers that record sessions: a session folder's recording.log replayed and checked
// as `coopdyna-cli replay SESSION --verify` does (needs the devices layer linked).
#pragma once

#include "files/RecordingFile.h"
#include "replay/RunReplay.h"

#include <QString>

namespace coopdyna::testing {

struct RecordingCheck {
    QString problem;      // "" when every run verified
    long decisions = 0;   // re-derived, over all runs
    long checkpoints = 0; // reproduced byte for byte
    int runs = 0;
};

inline RecordingCheck verifySession(const QString& directory) {
    RecordingCheck check;
    QString error;
    const std::optional<Recording> rec = openRecording(directory, error);
    if (!rec) {
        check.problem = error;
        return check;
    }
    if (rec->path.isEmpty()) {
        check.problem = QStringLiteral("no recording.log");
        return check;
    }
    for (const RecordedRun& run : rec->runs) {
        replay::RunReplay replay(rec->index, run.indexRun, run.maze, run.config,
                                 rec->path.toStdString());
        long decisions = 0, checkpoints = 0;
        const std::string d = replay.verify(&checkpoints, &decisions);
        if (!d.empty()) {
            check.problem = QString::fromStdString(d);
            return check;
        }
        check.decisions += decisions;
        check.checkpoints += checkpoints;
        ++check.runs;
    }
    return check;
}

} // namespace coopdyna::testing
