// A session's recording.log on disk (docs/recording.md): appended crash-safely as a run goes (a
// torn tail is cut before anything is appended), and opened for replay with each run's maze and
// settings, or, for a session recorded before the format, what it still holds and a notice.
#pragma once

#include "experiment/ExperimentConfig.h"
#include "grid/Maze.h"
#include "replay/DecisionLog.h"

#include <QFile>
#include <QString>
#include <QStringList>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace coopdyna {

// <session>/recording.log
QString recordingPath(const QString& sessionDirectory);
// The run's settings as the run record carries them (one line of JSON: sessionConfigJson).
std::string recordingConfigJson(const ExperimentConfig& config);

class RecordingLogWriter {
public:
    explicit RecordingLogWriter(QString path) : path_(std::move(path)) {}
    const QString& path() const { return path_; }
    // Appends `text` (whole records) and flushes; a new file begins with the format's line. Returns
    // what went wrong, naming the file, or "".
    QString append(const std::string& text);
    // Opens the file (append() does so first): an existing one is cut after its last whole record
    // (a crash may have torn it); one that is not a recording is left as it is (an error).
    QString open();

private:
    QString path_;
    std::unique_ptr<QFile> file_;
    bool fresh_ = true;
};

// One run of a recording, ready for replay.
struct RecordedRun {
    int run = 1;
    bool rig = false;
    Maze maze;
    ExperimentConfig config;
    std::size_t indexRun = 0; // its RunIndex in the recording's index
};

struct Recording {
    QString directory;
    QString path;                             // recording.log ("" for a session without one)
    std::shared_ptr<const std::string> bytes; // the file's text, which `index` points into
    replay::RecordingIndex index;
    std::vector<RecordedRun> runs; // one per run record, in file order
    QStringList notices;           // what is missing (a torn tail cut, a session before the format)
    // A session recorded before the format: its last checkpoint (run, text) and what it holds.
    std::optional<int> checkpointRun;
    std::string checkpointText;
};

// Reads `directory`'s recording; nullopt and `error` (naming the file, line and column) when it
// cannot be read. Changes nothing on disk.
std::optional<Recording> openRecording(const QString& directory, QString& error);

} // namespace coopdyna
