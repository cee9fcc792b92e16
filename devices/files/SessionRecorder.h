// Records a session as it runs into one folder: each run's maze and parameters, one CSV row per leg
// as it ends (flushed, so that a crash loses nothing recorded) and an event log.
#pragma once

#include "experiment/ExperimentConfig.h"
#include "experiment/GridExecutor.h"
#include "files/LegsCsv.h"
#include "files/RecordingFile.h"
#include "files/SessionEventLog.h"
#include "grid/Maze.h"

#include <QFile>
#include <QJsonObject>
#include <QString>
#include <QStringList>
#include <memory>

namespace coopdyna {

// What ran a recorded session's run, as its checkpoint's options line says (SessionResume.h): the
// grid executor or the rig; one never resumes as the other.
enum class SessionKind { Grid, Rig };

// The parameters of a run as JSON (the session's `run-N-parameters.json`).
QJsonObject experimentConfigJson(const ExperimentConfig& config);

class SessionRecorder {
public:
    // `directory` is the session folder itself; it is created on first use.
    explicit SessionRecorder(QString directory);

    // <GenericDataLocation>/coopdyna/sessions/<yyyyMMdd-HHmmss> (~/.local/share/coopdyna/sessions:
    // one folder name, not the organisation's and the application's both), with a suffix if that
    // folder exists already.
    static QString defaultDirectory();

    const QString& directory() const { return directory_; }
    static constexpr const char* kLegsHeader = kLegsCsvHeader; // files/LegsCsv.h

    // Each returns an empty string on success, else what went wrong (naming the file).
    QString beginRun(int run, const Maze& maze, const ExperimentConfig& config);
    QString recordLeg(const LegRecord& leg);
    // One events.log line: the time, then the event (files/SessionEventLog.h).
    QString recordEvent(const SessionEvent& event);
    // <session>/checkpoint.txt (SessionResume.h), atomically: run `run`'s executor and the number
    // of legs.csv rows written so far, for `coopdyna --resume SESSION`. A rig run's team is
    // checkpointed only between two decision steps (RigTrialSupervisor::betweenSteps).
    QString writeCheckpoint(int run, const ExperimentConfig& config, const GridExecutor& executor,
                            SessionKind kind = SessionKind::Grid);
    // The same with the executor's checkpoint text already written (on another thread).
    QString writeCheckpoint(int run, const ExperimentConfig& config,
                            const std::string& executorText, SessionKind kind);
    // Appends whole records to <session>/recording.log (files/RecordingFile.h, docs/recording.md).
    QString appendRecording(const std::string& records);
    // The complete rows of legs.csv (those of earlier app sessions included), once it is open.
    long legRows() const { return legRows_; }
    // Legs capped at the step limit among those rows (written in checkpoints as `capped_legs`):
    // counted as they are recorded, from `n` (a resumed session's checkpoint says how many).
    long cappedLegs() const { return cappedLegs_; }
    void setCappedLegs(long n) { cappedLegs_ = n; }
    // The names of the threads it has written on, in order of first use (tests).
    const QStringList& writerThreads() const { return writerThreads_; }

private:
    QString open();

    QString directory_;
    long legRows_ = 0;
    long cappedLegs_ = 0;
    std::unique_ptr<QFile> legs_;
    std::unique_ptr<QFile> events_;
    std::unique_ptr<RecordingLogWriter> recording_;
    QStringList writerThreads_;
};

} // namespace coopdyna
