#include "files/SessionRecorder.h"

#include "experiment/Checkpoint.h"
#include "files/ExperimentCheckpointFile.h"
#include "files/ExperimentConfigJson.h"
#include "files/MazeFile.h"
#include "files/SessionResume.h"

#include <QDateTime>
#include <QDir>
#include <QJsonDocument>
#include <QSaveFile>
#include <QStandardPaths>
#include <QThread>
#include <algorithm>

namespace coopdyna {

QJsonObject experimentConfigJson(const ExperimentConfig& c) {
    return experimentConfigToJson(c, ConfigJsonKeys::Parameters);
}

SessionRecorder::SessionRecorder(QString directory) : directory_(std::move(directory)) {}

QString SessionRecorder::defaultDirectory() {
    const QString base = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) +
                         QStringLiteral("/sessions/");
    const QString stamp =
        QDateTime::currentDateTimeUtc().toString(QStringLiteral("yyyyMMdd-HHmmss"));
    QString dir = base + stamp;
    for (int i = 2; QFileInfo::exists(dir); ++i)
        dir = base + stamp + QStringLiteral("-%1").arg(i);
    return dir;
}

QString SessionRecorder::open() {
    if (const QString thread = QThread::currentThread()->objectName();
        !writerThreads_.contains(thread))
        writerThreads_ << thread;
    if (legs_ && events_) return {};
    if (!QDir().mkpath(directory_))
        return QStringLiteral("%1: cannot create the session folder").arg(directory_);
    const QDir dir(directory_);
    auto legs = std::make_unique<QFile>(dir.filePath(QStringLiteral("legs.csv")));
    legRows_ = 0;
    bool fresh = true;
    if (legs->exists() && legs->size() > 0) {
        // Appending to an earlier session's file: count its rows (a checkpoint counts all of them).
        // A torn last line (a crash mid-write) was never counted by a checkpoint: it goes.
        QFile existing(legs->fileName());
        if (!existing.open(QIODevice::ReadOnly))
            return QStringLiteral("%1: cannot read: %2")
                .arg(existing.fileName(), existing.errorString());
        const QByteArray text = existing.readAll();
        existing.close();
        const qsizetype whole = text.lastIndexOf('\n') + 1;
        if (whole != text.size() && !QFile::resize(legs->fileName(), whole))
            return QStringLiteral("%1: cannot cut its torn last line").arg(legs->fileName());
        legRows_ = std::max<long>(0, static_cast<long>(text.left(whole).count('\n')) - 1);
        fresh = whole == 0;
    }
    if (!legs->open(QIODevice::WriteOnly | QIODevice::Append | QIODevice::Text))
        return QStringLiteral("%1: cannot write: %2").arg(legs->fileName(), legs->errorString());
    if (fresh) {
        legs->write(kLegsCsvHeader);
        legs->write("\n");
        legs->flush();
    }
    auto events = std::make_unique<QFile>(dir.filePath(QStringLiteral("events.log")));
    if (!events->open(QIODevice::WriteOnly | QIODevice::Append | QIODevice::Text))
        return QStringLiteral("%1: cannot write: %2")
            .arg(events->fileName(), events->errorString());
    legs_ = std::move(legs);
    events_ = std::move(events);
    return {};
}

QString SessionRecorder::beginRun(int run, const Maze& maze, const ExperimentConfig& config) {
    if (QString e = open(); !e.isEmpty()) return e;
    const QDir dir(directory_);
    const QString mazePath = dir.filePath(QStringLiteral("run-%1.maze").arg(run));
    if (const std::string e = saveMazeFile(maze, mazePath); !e.empty())
        return QString::fromStdString(e);
    QJsonObject json = experimentConfigJson(config);
    json.insert("run", run);
    json.insert("maze", QStringLiteral("run-%1.maze").arg(run));
    json.insert("started-utc", QDateTime::currentDateTimeUtc().toString(Qt::ISODateWithMs));
    QSaveFile file(dir.filePath(QStringLiteral("run-%1-parameters.json").arg(run)));
    if (!file.open(QIODevice::WriteOnly))
        return QStringLiteral("%1: cannot write").arg(file.fileName());
    file.write(QJsonDocument(json).toJson());
    if (!file.commit())
        return QStringLiteral("%1: cannot write: %2").arg(file.fileName(), file.errorString());
    return recordEvent(sessionEvent(SessionEventType::Started, std::nullopt,
                                    QStringLiteral("run %1 started (%2, %3 robot(s), seed %4)")
                                        .arg(run)
                                        .arg(QString::fromLatin1(modeName(config.mode)))
                                        .arg(config.robots)
                                        .arg(config.seed))
                           .with("run", run)
                           .with("mode", QString::fromLatin1(modeName(config.mode)))
                           .with("robots", config.robots)
                           .with("seed", QString::number(config.seed)));
}

QString SessionRecorder::recordLeg(const LegRecord& leg) {
    if (QString e = open(); !e.isEmpty()) return e;
    const QByteArray row = QByteArray::fromStdString(legsCsvRow(leg) + "\n");
    if (legs_->write(row) != row.size() || !legs_->flush())
        return QStringLiteral("%1: cannot write: %2").arg(legs_->fileName(), legs_->errorString());
    ++legRows_;
    if (leg.capped) ++cappedLegs_;
    return {};
}

QString SessionRecorder::writeCheckpoint(int run, const ExperimentConfig& config,
                                         const GridExecutor& executor, SessionKind kind) {
    return writeCheckpoint(run, config, coopdyna::writeCheckpoint(executor), kind);
}

QString SessionRecorder::writeCheckpoint(int run, const ExperimentConfig& config,
                                         const std::string& executorText, SessionKind kind) {
    if (QString e = open(); !e.isEmpty()) return e;
    try {
        saveExperimentCheckpoint(
            sessionCheckpointPath(directory_),
            {sessionCheckpointOptions(config, kind), run, legRows_, executorText, cappedLegs_});
    } catch (const std::exception& e) {
        return QString::fromStdString(e.what());
    }
    return {};
}

QString SessionRecorder::appendRecording(const std::string& records) {
    if (QString e = open(); !e.isEmpty()) return e;
    if (!recording_) recording_ = std::make_unique<RecordingLogWriter>(recordingPath(directory_));
    return recording_->append(records);
}

QString SessionRecorder::recordEvent(const SessionEvent& event) {
    if (QString e = open(); !e.isEmpty()) return e;
    const QByteArray line = (QDateTime::currentDateTimeUtc().toString(Qt::ISODateWithMs) + ' ' +
                             formatSessionEvent(event) + '\n')
                                .toUtf8();
    if (events_->write(line) != line.size() || !events_->flush())
        return QStringLiteral("%1: cannot write: %2")
            .arg(events_->fileName(), events_->errorString());
    return {};
}

} // namespace coopdyna
