#include "files/RecordingFile.h"

#include "files/MazeFile.h"
#include "files/SessionResume.h"

#include <QDir>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonParseError>

namespace coopdyna {

QString recordingPath(const QString& sessionDirectory) {
    return QDir(sessionDirectory).filePath(QStringLiteral("recording.log"));
}

std::string recordingConfigJson(const ExperimentConfig& config) {
    return QJsonDocument(sessionConfigJson(config)).toJson(QJsonDocument::Compact).toStdString();
}

QString RecordingLogWriter::open() {
    if (file_) return {};
    auto file = std::make_unique<QFile>(path_);
    fresh_ = true;
    if (file->exists() && file->size() > 0) {
        QFile existing(path_);
        if (!existing.open(QIODevice::ReadOnly))
            return QStringLiteral("%1: cannot read: %2").arg(path_, existing.errorString());
        const QByteArray text = existing.readAll();
        existing.close();
        std::size_t whole = 0;
        try {
            whole = replay::wholeRecordBytes(std::string_view(text.constData(), text.size()));
        } catch (const std::exception& e) {
            return QStringLiteral("%1 (not appended to)").arg(QString::fromStdString(e.what()));
        }
        if (whole != static_cast<std::size_t>(text.size()) &&
            !QFile::resize(path_, static_cast<qint64>(whole)))
            return QStringLiteral("%1: cannot cut its torn last record").arg(path_);
        fresh_ = whole == 0;
    }
    if (!file->open(QIODevice::WriteOnly | QIODevice::Append))
        return QStringLiteral("%1: cannot write: %2").arg(path_, file->errorString());
    file_ = std::move(file);
    return {};
}

QString RecordingLogWriter::append(const std::string& text) {
    if (QString e = open(); !e.isEmpty()) return e;
    if (text.empty()) return {};
    const std::string magic = fresh_ ? std::string(replay::kRecordingMagic) + "\n" : std::string();
    if (!magic.empty() && file_->write(magic.data(), static_cast<qint64>(magic.size())) !=
                              static_cast<qint64>(magic.size()))
        return QStringLiteral("%1: cannot write: %2").arg(path_, file_->errorString());
    const auto n = file_->write(text.data(), static_cast<qint64>(text.size()));
    if (n != static_cast<qint64>(text.size()) || !file_->flush())
        return QStringLiteral("%1: cannot write: %2").arg(path_, file_->errorString());
    fresh_ = false;
    return {};
}

namespace {

std::optional<Maze> runMaze(const QString& directory, int run, QString& error) {
    const QString path = QDir(directory).filePath(QStringLiteral("run-%1.maze").arg(run));
    const MazeLoad load = loadMazeFile(path);
    if (!load.maze) {
        error = QString::fromStdString(load.error);
        return std::nullopt;
    }
    return *load.maze;
}

} // namespace

std::optional<Recording> openRecording(const QString& directory, QString& error) {
    Recording rec;
    rec.directory = directory;
    if (!QFileInfo(directory).isDir()) {
        error = QStringLiteral("%1: no such session folder").arg(directory);
        return std::nullopt;
    }
    const QString path = recordingPath(directory);
    if (!QFileInfo::exists(path)) {
        // A session from before the recording format: its legs, events and last checkpoint.
        rec.notices << QStringLiteral("%1 was recorded before the replay format: it has no "
                                      "recording.log, so no decisions, "
                                      "poses or checkpoints along the way; legs.csv, events.log "
                                      "and the last checkpoint "
                                      "(the state where it stopped) are all it holds")
                           .arg(directory);
        if (const auto kind = sessionCheckpointKind(directory)) {
            QString problem;
            if (std::optional<SessionResume> last = loadSessionResume(directory, problem, *kind)) {
                RecordedRun run;
                run.run = last->run;
                run.rig = *kind == SessionKind::Rig;
                run.maze = last->maze;
                run.config = last->config;
                rec.runs.push_back(run);
                rec.checkpointRun = last->run;
                rec.checkpointText = last->checkpointText;
            } else {
                rec.notices
                    << QStringLiteral("its last checkpoint cannot be read: %1").arg(problem);
            }
        } else {
            rec.notices << QStringLiteral("it has no readable checkpoint.txt either");
        }
        return rec;
    }
    rec.path = path;
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly)) {
        error = QStringLiteral("%1: cannot read: %2").arg(path, file.errorString());
        return std::nullopt;
    }
    const QByteArray data = file.readAll();
    auto bytes =
        std::make_shared<std::string>(data.constData(), static_cast<std::size_t>(data.size()));
    rec.bytes = bytes;
    try {
        rec.index = replay::indexRecording(*bytes, path.toStdString());
    } catch (const replay::RecordingError& e) {
        error = QString::fromStdString(e.what());
        return std::nullopt;
    }
    if (rec.index.wholeBytes < bytes->size())
        rec.notices << QStringLiteral("%1: its last %2 bytes are a torn record (the session ended "
                                      "while writing it); replayed up to the record before")
                           .arg(path)
                           .arg(bytes->size() - rec.index.wholeBytes);
    for (std::size_t i = 0; i < rec.index.runs.size(); ++i) {
        const replay::RunIndex& ri = rec.index.runs[i];
        const long line = rec.index.entries[ri.first].line;
        const QString where = QStringLiteral("%1:%2").arg(path).arg(line);
        QJsonParseError parse;
        const QJsonDocument doc = QJsonDocument::fromJson(
            QByteArray(ri.config.data(), static_cast<qsizetype>(ri.config.size())), &parse);
        QString problem;
        std::optional<ExperimentConfig> config;
        if (!doc.isObject())
            problem =
                QStringLiteral("the run's settings are not JSON (%1)").arg(parse.errorString());
        else
            config = sessionConfigFromJson(doc.object(), problem);
        if (!config) {
            error = QStringLiteral("%1: run %2: %3").arg(where).arg(ri.run).arg(problem);
            return std::nullopt;
        }
        std::optional<Maze> maze = runMaze(directory, ri.run, problem);
        if (!maze) {
            error = QStringLiteral("%1: run %2: %3").arg(where).arg(ri.run).arg(problem);
            return std::nullopt;
        }
        RecordedRun run;
        run.run = ri.run;
        run.rig = ri.rig;
        run.maze = *maze;
        run.config = *config;
        run.indexRun = i;
        rec.runs.push_back(run);
    }
    return rec;
}

} // namespace coopdyna
