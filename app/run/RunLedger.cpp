#include "RunLedger.h"

#include "RecorderThread.h"
#include "experiment/Checkpoint.h"
#include "files/ExperimentCheckpointFile.h"
#include "files/SessionResume.h"

#include <QDir>
#include <QLoggingCategory>

Q_LOGGING_CATEGORY(lcRunSession, "coopdyna.gui.session")

namespace coopdyna {

CheckpointTextPtr checkpointText(const GridExecutor& executor) {
    return std::make_shared<const CheckpointText>(
        CheckpointText{writeCheckpoint(executor), QThread::currentThread()->objectName()});
}

RunLedger::RunLedger(SessionKind kind, QObject* parent) : QObject(parent), kind_(kind) {}

RunLedger::~RunLedger() {
    if (resumeReader_) resumeReader_->wait();
    close();
}

QString RunLedger::directory() const {
    return recorder_ ? recorder_->directory() : QString();
}

void RunLedger::close() {
    recorder_.reset(); // RecorderThread's destructor writes what is queued
}

void RunLedger::openRecorder(const QString& directory) {
    if (directory.isEmpty()) {
        recorder_.reset();
        return;
    }
    if (recorder_ && recorder_->directory() == directory) return;
    recorder_ = std::make_unique<RecorderThread>(directory);
    connect(recorder_.get(), &RecorderThread::failed, this, [this](const QString& e) {
        reportOnce(RunCause::Recording, tr("Recording failed (the run goes on): %1").arg(e));
    });
}

void RunLedger::beginRun(const TrialSetup& setup, std::function<QString(SessionRecorder&)> more) {
    ++run_;
    reported_.clear();
    config_ = setup.config;
    openRecorder(setup.recordDirectory);
    if (!recorder_) return;
    recorder_->post([this, run = run_, maze = setup.maze, config = setup.config, kind = kind_,
                     more = std::move(more)](SessionRecorder& r) {
        QString e = r.beginRun(run, maze, config);
        if (e.isEmpty() && more) e = more(r);
        if (!e.isEmpty()) return e;
        // The executor the run starts with (the grid's, and the rig supervisor's team), made here
        // and not on the owner's thread: for a big team the text is megabytes.
        const CheckpointTextPtr text = checkpointText(GridExecutor(maze, config, run));
        {
            const std::lock_guard lock(threadsMutex_);
            checkpointThreads_ << text->madeOn;
        }
        return r.writeCheckpoint(run, config, text->text, kind);
    });
}

QString RunLedger::continueRun(const SessionResume& resume, const SessionEvent& event) {
    // The recorder of this folder writes what it still has before legs.csv is cut under it.
    if (recorder_ && recorder_->directory() == resume.directory) recorder_.reset();
    try {
        cutLegsCsv(QDir(resume.directory).filePath(QStringLiteral("legs.csv")), resume.legsBytes);
    } catch (const std::exception& e) {
        return tr("Cannot resume: %1").arg(QString::fromStdString(e.what()));
    }
    run_ = resume.run;
    reported_.clear();
    config_ = resume.config;
    openRecorder(resume.directory); // reopened on the cut legs.csv: its rows are counted again
    recorder_->post([capped = resume.cappedLegs](SessionRecorder& r) {
        r.setCappedLegs(capped);
        return QString();
    });
    record(event);
    return {};
}

bool RunLedger::readResume(const QString& directory,
                           std::function<void(std::shared_ptr<SessionResume>, QString)> done) {
    if (resumeQueued_ || (resumeReader_ && !resumeReader_->isFinished())) return false;
    if (resumeReader_) resumeReader_->wait();
    // Read once this session's writes posted so far are on disk (a stop's checkpoint and rows may
    // be of that very folder).
    resumeQueued_ = true;
    afterWrites([this, directory, done = std::move(done)] {
        resumeQueued_ = false;
        startReader(directory, done);
    });
    return true;
}

void RunLedger::startReader(const QString& directory,
                            std::function<void(std::shared_ptr<SessionResume>, QString)> done) {
    // A checkpoint is a few kilobytes to a few megabytes: read and checked on a reader thread;
    // nothing changes until it is back here.
    resumeReader_.reset(QThread::create([this, directory, kind = kind_, done = std::move(done)] {
        QString error;
        std::optional<SessionResume> loaded = loadSessionResume(directory, error, kind);
        auto resume = loaded ? std::make_shared<SessionResume>(std::move(*loaded)) : nullptr;
        const QString reader = QThread::currentThread()->objectName();
        QMetaObject::invokeMethod(
            this,
            [this, resume, error, reader, done] {
                resumeReadThread_ = reader;
                if (!resume) qCWarning(lcRunSession).noquote() << "resume:" << error;
                done(resume, error);
            },
            Qt::QueuedConnection);
    }));
    resumeReader_->setObjectName(QStringLiteral("resume-reader"));
    resumeReader_->start();
}

void RunLedger::recordLeg(const LegRecord& leg) {
    if (recorder_) recorder_->post([leg](SessionRecorder& r) { return r.recordLeg(leg); });
}

void RunLedger::recordDecisions(std::string records) {
    if (!recorder_ || records.empty()) return;
    recorder_->post(
        [records = std::move(records)](SessionRecorder& r) { return r.appendRecording(records); });
}

void RunLedger::postCheckpoint(int run, long trial, CheckpointTextPtr text, bool last) {
    if (!recorder_ || !text || run != run_ || (trial != trial_ && !last)) return;
    recorder_->post([this, run, config = config_, kind = kind_, text](SessionRecorder& r) {
        {
            const std::lock_guard lock(threadsMutex_);
            checkpointThreads_ << text->madeOn;
        }
        return r.writeCheckpoint(run, config, text->text, kind);
    });
}

void RunLedger::afterWrites(std::function<void()> then) {
    if (!recorder_) {
        QMetaObject::invokeMethod(this, std::move(then), Qt::QueuedConnection);
        return;
    }
    // The recorder runs this after the writes before it; `this` outlives it (close() flushes).
    recorder_->post([this, then = std::move(then)](SessionRecorder&) {
        QMetaObject::invokeMethod(this, then, Qt::QueuedConnection);
        return QString();
    });
}

void RunLedger::flush() {
    if (recorder_) recorder_->flush();
}

void RunLedger::reportOnce(RunCause cause, const QString& message) {
    if (reported_.contains(cause)) return;
    reported_ << cause;
    qCWarning(lcRunSession).noquote() << runCauseKey(cause) << message;
    emit errorOccurred(cause, message);
}

void RunLedger::clearReported(RunCause cause) {
    reported_.removeAll(cause);
}

QStringList RunLedger::writerThreads() {
    return recorder_ ? recorder_->writerThreads() : QStringList();
}

QStringList RunLedger::checkpointTextThreads() const {
    const std::lock_guard lock(threadsMutex_);
    return checkpointThreads_;
}

} // namespace coopdyna
