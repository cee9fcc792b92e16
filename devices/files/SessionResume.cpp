#include "files/SessionResume.h"

#include "experiment/Checkpoint.h"
#include "files/ExperimentCheckpointFile.h"
#include "files/ExperimentConfigJson.h"
#include "files/MazeFile.h"
#include "files/SessionRecorder.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QUrl>
#include <algorithm>

namespace coopdyna {

namespace {
constexpr const char* kOptionsPrefix = "gui-session ";
constexpr const char* kRigOptionsPrefix = "rig-session ";

// The maze-changed events of run `run` in events.log at or after `from` (a torn last line, as a
// kill leaves it, is not read); throws ExperimentCheckpointError "FILE:LINE: ..." otherwise.
std::vector<RecordedMazeChange> recordedMazeChanges(const QString& path, int run, const char* atKey,
                                                    long from) {
    std::vector<RecordedMazeChange> changes;
    if (!QFile::exists(path)) return changes;
    std::vector<SessionEventLine> lines;
    try {
        lines = loadSessionEvents(path, TornTail::Skip);
    } catch (const std::runtime_error& e) {
        throw ExperimentCheckpointError(e.what());
    }
    int lineRun = 0;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        const SessionEvent& e = lines[i].event;
        if (e.type == SessionEventType::Started || e.type == SessionEventType::SessionResumed)
            lineRun = e.field(QStringLiteral("run")).toInt();
        if (e.type != SessionEventType::MazeChanged || lineRun != run) continue;
        QString problem;
        const std::optional<RecordedMazeChange> change =
            recordedMazeChange(e, QLatin1String(atKey), &problem);
        if (!change)
            throw ExperimentCheckpointError(path.toStdString() + ":" + std::to_string(i + 1) +
                                            ": " + problem.toStdString());
        if (change->at >= from) changes.push_back(*change);
    }
    std::stable_sort(
        changes.begin(), changes.end(),
        [](const RecordedMazeChange& a, const RecordedMazeChange& b) { return a.at < b.at; });
    return changes;
}

std::optional<SessionKind> kindOfOptions(const std::string& options) {
    if (options.rfind(kOptionsPrefix, 0) == 0) return SessionKind::Grid;
    if (options.rfind(kRigOptionsPrefix, 0) == 0) return SessionKind::Rig;
    return std::nullopt;
}
} // namespace

QString sessionCheckpointPath(const QString& sessionDirectory) {
    return QDir(sessionDirectory).filePath(QStringLiteral("checkpoint.txt"));
}

QJsonObject sessionConfigJson(const ExperimentConfig& c) {
    return experimentConfigToJson(c, ConfigJsonKeys::Session);
}

std::string sessionCheckpointOptions(const ExperimentConfig& config, SessionKind kind) {
    return (kind == SessionKind::Rig ? kRigOptionsPrefix : kOptionsPrefix) +
           QUrl::toPercentEncoding(
               QString::fromUtf8(
                   QJsonDocument(sessionConfigJson(config)).toJson(QJsonDocument::Compact)))
               .toStdString();
}

std::optional<ExperimentConfig> sessionConfigFromJson(const QJsonObject& json, QString& error) {
    return experimentConfigFromJson(json, ConfigJsonKeys::Session, error);
}

// Only the first two lines: the window asks on its own thread, and a big team's checkpoint is
// megabytes.
std::optional<SessionKind> sessionCheckpointKind(const QString& sessionDirectory) {
    QFile file(sessionCheckpointPath(sessionDirectory));
    if (!file.open(QIODevice::ReadOnly)) return std::nullopt;
    file.readLine(256); // the magic line
    const QByteArray options = file.readLine(64);
    if (!options.startsWith("options ")) return std::nullopt;
    return kindOfOptions(options.mid(8).toStdString());
}

std::optional<SessionResume> loadSessionResume(const QString& directory, QString& error,
                                               SessionKind expected) {
    const QDir dir(directory);
    if (!QFileInfo(directory).isDir()) {
        error = QStringLiteral("%1: not a session folder (no such directory)").arg(directory);
        return std::nullopt;
    }
    const QString checkpointPath = sessionCheckpointPath(directory);
    if (!QFileInfo::exists(checkpointPath)) {
        error = QStringLiteral("%1: no checkpoint: the session has no grid-executor run to resume")
                    .arg(checkpointPath);
        return std::nullopt;
    }
    try {
        const ExperimentCheckpoint checkpoint = loadExperimentCheckpoint(checkpointPath);
        const std::string cp = checkpointPath.toStdString();
        const std::optional<SessionKind> kind = kindOfOptions(checkpoint.options);
        if (!kind)
            throw ExperimentCheckpointError(
                cp + ":2:9: not the checkpoint of a coopdyna session (a coopdyna-cli "
                     "experiment checkpoint resumes with coopdyna-cli)");
        if (*kind != expected)
            throw ExperimentCheckpointError(
                cp + (*kind == SessionKind::Rig
                          ? ":2:9: the checkpoint of a rig session: it resumes on the rig, not on "
                            "the grid executor"
                          : ":2:9: the checkpoint of a grid-executor session: it resumes on the "
                            "grid executor, not on the rig"));
        const std::size_t prefix =
            std::string(*kind == SessionKind::Rig ? kRigOptionsPrefix : kOptionsPrefix).size();
        const QByteArray settings =
            QUrl::fromPercentEncoding(QByteArray::fromStdString(checkpoint.options.substr(prefix)))
                .toUtf8();
        QJsonParseError parse{};
        const QJsonDocument doc = QJsonDocument::fromJson(settings, &parse);
        QString problem = parse.error != QJsonParseError::NoError ? parse.errorString()
                          : !doc.isObject() ? QStringLiteral("not a JSON object")
                                            : QString();
        std::optional<ExperimentConfig> config;
        if (problem.isEmpty()) config = sessionConfigFromJson(doc.object(), problem);
        if (!config)
            throw ExperimentCheckpointError(cp +
                                            ":2:21: the run's settings: " + problem.toStdString());

        const QString mazePath = dir.filePath(QStringLiteral("run-%1.maze").arg(checkpoint.run));
        const MazeLoad maze = loadMazeFile(mazePath);
        if (!maze.maze) throw ExperimentCheckpointError(maze.error);

        SessionResume r;
        r.directory = directory;
        r.maze = *maze.maze;
        r.config = *config;
        r.run = checkpoint.run;
        r.csvRows = checkpoint.csvRows;
        r.cappedLegs = checkpoint.cappedLegs;
        r.kind = *kind;
        r.checkpointSource =
            cp + " (from line " + std::to_string(kExperimentCheckpointEngineLine) + ")";
        r.executor = std::make_unique<GridExecutor>(r.maze, r.config, r.run);
        try {
            restoreCheckpoint(*r.executor, checkpoint.executor, r.checkpointSource);
        } catch (const CheckpointError& e) {
            throw ExperimentCheckpointError(e.what());
        }
        LegsCsvPrefix legs =
            readLegsCsvPrefix(dir.filePath(QStringLiteral("legs.csv")), checkpoint.csvRows);
        r.legsBytes = legs.bytes;
        r.keptLegs = std::move(legs.legs);
        r.checkpointText = checkpoint.executor;
        r.mazeChanges = recordedMazeChanges(dir.filePath(QStringLiteral("events.log")), r.run,
                                            r.kind == SessionKind::Rig ? "decision" : "tick",
                                            r.executor->ticks());
        return r;
    } catch (const std::exception& e) {
        // ExperimentCheckpointError, and the executor's own refusal of a maze or config.
        error = QString::fromStdString(e.what());
        return std::nullopt;
    }
}

} // namespace coopdyna
