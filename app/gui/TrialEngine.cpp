#include "TrialEngine.h"

namespace coopdyna {

TrialEngine::TrialEngine(QObject* parent)
    : QObject(parent), worker_(std::make_unique<EngineWorker>(abort_)) {
    qRegisterMetaType<TrialSetup>();
    qRegisterMetaType<LegRecord>();
    qRegisterMetaType<EngineState>();
    qRegisterMetaType<TeamSnapshotPtr>();
    qRegisterMetaType<RunCause>();
    qRegisterMetaType<MazeChangeRequest>();
    qRegisterMetaType<Maze>();
    thread_.setObjectName(QStringLiteral("engine"));
    worker_->moveToThread(&thread_);
    EngineWorker* w = worker_.get();
    constexpr auto queued = Qt::QueuedConnection;
    connect(this, &TrialEngine::setupRequested, w, &EngineWorker::setSetup, queued);
    connect(this, &TrialEngine::startRequested, w, &EngineWorker::start, queued);
    connect(this, &TrialEngine::pauseRequested, w, &EngineWorker::pause, queued);
    connect(this, &TrialEngine::stepRequested, w, &EngineWorker::step, queued);
    connect(this, &TrialEngine::stopRequested, w, &EngineWorker::stop, queued);
    connect(this, &TrialEngine::speedRequested, w, &EngineWorker::setTicksPerSecond, queued);
    connect(this, &TrialEngine::workerEmergencyStopRequested, w, &EngineWorker::emergencyStop,
            queued);
    connect(this, &TrialEngine::resumeRequested, w, &EngineWorker::resumeSession, queued);
    connect(this, &TrialEngine::releaseRequested, w, &EngineWorker::releaseEmergencyStop, queued);
    connect(this, &TrialEngine::mazeChangeRequested, w, &EngineWorker::changeMaze, queued);
    connect(w, &EngineWorker::mazeChangeRefused, this, &TrialEngine::mazeChangeRefused, queued);
    connect(w, &EngineWorker::mazeChangeApplied, this, &TrialEngine::mazeChangeApplied, queued);
    connect(
        w, &EngineWorker::stateChanged, this,
        [this](EngineState s) {
            latched_ =
                s == EngineState::EmergencyStopped &&
                (latched_ || state_ == EngineState::Running || state_ == EngineState::Paused);
            state_ = s;
            emit stateChanged(s);
        },
        queued);
    connect(w, &EngineWorker::snapshotReady, this, &TrialEngine::snapshotReady, queued);
    connect(w, &EngineWorker::legEnded, this, &TrialEngine::legEnded, queued);
    connect(w, &EngineWorker::runStarted, this, &TrialEngine::runStarted, queued);
    connect(w, &EngineWorker::errorOccurred, this, &TrialEngine::errorOccurred, queued);
    connect(w, &EngineWorker::sessionResumed, this, &TrialEngine::sessionResumed, queued);
    thread_.start();
}

TrialEngine::~TrialEngine() {
    // Shutdown only: the batch of ticks ends at once (abort), then the worker records the stop
    // before its thread ends, so the session log is complete.
    abort_->store(true);
    QMetaObject::invokeMethod(worker_.get(), &EngineWorker::stop, Qt::BlockingQueuedConnection);
    thread_.quit();
    thread_.wait();
    // The thread has ended: deleting the worker (and its timer) from here is safe.
    worker_.reset();
}

void TrialEngine::setSetup(const TrialSetup& setup) {
    emit setupRequested(setup);
}
void TrialEngine::releaseEmergencyStop() {
    emit releaseRequested();
}
void TrialEngine::changeMaze(const MazeChangeRequest& request) {
    emit mazeChangeRequested(request);
}
void TrialEngine::start() {
    emit startRequested();
}
void TrialEngine::pause() {
    emit pauseRequested();
}
void TrialEngine::step() {
    emit stepRequested();
}
void TrialEngine::stop() {
    emit stopRequested();
}
void TrialEngine::setTicksPerSecond(double ticksPerSecond) {
    emit speedRequested(ticksPerSecond);
}
void TrialEngine::resumeSession(const QString& sessionDirectory) {
    emit resumeRequested(sessionDirectory);
}

void TrialEngine::emergencyStop() {
    abort_->store(true);
    emit emergencyStopRequested();
    emit workerEmergencyStopRequested();
}

void TrialEngine::flushRecording() {
    QMetaObject::invokeMethod(
        worker_.get(), [this] { worker_->session().flush(); }, Qt::BlockingQueuedConnection);
}

QStringList TrialEngine::recordingThreads() {
    QStringList threads;
    QMetaObject::invokeMethod(
        worker_.get(), [&] { threads = worker_->session().writerThreads(); },
        Qt::BlockingQueuedConnection);
    return threads;
}

QStringList TrialEngine::checkpointTextThreads() {
    QStringList threads;
    QMetaObject::invokeMethod(
        worker_.get(), [&] { threads = worker_->session().checkpointTextThreads(); },
        Qt::BlockingQueuedConnection);
    return threads;
}

} // namespace coopdyna
