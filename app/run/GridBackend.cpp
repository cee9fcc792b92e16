#include "GridBackend.h"

namespace coopdyna {

GridBackend::GridBackend(QObject* parent)
    : RunBackend(parent), worker_(std::make_unique<EngineWorker>(abort_)) {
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
    connect(this, &GridBackend::setupRequested, w, &EngineWorker::setSetup, queued);
    connect(this, &GridBackend::startRequested, w, &EngineWorker::start, queued);
    connect(this, &GridBackend::pauseRequested, w, &EngineWorker::pause, queued);
    connect(this, &GridBackend::stepRequested, w, &EngineWorker::step, queued);
    connect(this, &GridBackend::stopRequested, w, &EngineWorker::stop, queued);
    connect(this, &GridBackend::speedRequested, w, &EngineWorker::setTicksPerSecond, queued);
    connect(this, &GridBackend::workerEmergencyStopRequested, w, &EngineWorker::emergencyStop,
            queued);
    connect(this, &GridBackend::resumeRequested, w, &EngineWorker::resumeSession, queued);
    connect(this, &GridBackend::releaseRequested, w, &EngineWorker::releaseEmergencyStop, queued);
    connect(this, &GridBackend::mazeChangeRequested, w, &EngineWorker::changeMaze, queued);
    connect(w, &EngineWorker::mazeChangeRefused, this, &GridBackend::mazeChangeRefused, queued);
    connect(w, &EngineWorker::mazeChangeApplied, this, &GridBackend::mazeChangeApplied, queued);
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
    connect(w, &EngineWorker::snapshotReady, this, &GridBackend::snapshotReady, queued);
    connect(w, &EngineWorker::legEnded, this, &GridBackend::legEnded, queued);
    connect(w, &EngineWorker::runStarted, this, &GridBackend::runStarted, queued);
    connect(w, &EngineWorker::errorOccurred, this, &GridBackend::errorOccurred, queued);
    connect(w, &EngineWorker::sessionResumed, this, &GridBackend::sessionResumed, queued);
    thread_.start();
}

GridBackend::~GridBackend() {
    // Shutdown only: the batch of ticks ends at once (abort), then the worker records the stop
    // before its thread ends, so the session log is complete.
    abort_->store(true);
    QMetaObject::invokeMethod(worker_.get(), &EngineWorker::stop, Qt::BlockingQueuedConnection);
    thread_.quit();
    thread_.wait();
    // The thread has ended: deleting the worker (and its timer) from here is safe.
    worker_.reset();
}

BackendTraits GridBackend::traits() const {
    BackendTraits t;
    t.title = tr("grid executor");
    t.sessionKind = SessionKind::Grid;
    t.pointName = QStringLiteral("tick");
    t.speed = BackendTraits::Speed::TicksPerSecond;
    t.steps = true;
    return t;
}

void GridBackend::setSetup(const TrialSetup& setup) {
    emit setupRequested(setup);
}
void GridBackend::releaseEmergencyStop() {
    emit releaseRequested();
}
void GridBackend::changeMaze(const MazeChangeRequest& request) {
    emit mazeChangeRequested(request);
}
void GridBackend::start() {
    emit startRequested();
}
void GridBackend::pause() {
    emit pauseRequested();
}
void GridBackend::step() {
    emit stepRequested();
}
void GridBackend::stop() {
    emit stopRequested();
}
void GridBackend::setTicksPerSecond(double ticksPerSecond) {
    emit speedRequested(ticksPerSecond);
}
void GridBackend::resumeSession(const QString& sessionDirectory) {
    emit resumeRequested(sessionDirectory);
}

void GridBackend::emergencyStop() {
    abort_->store(true);
    emit emergencyStopRequested();
    emit workerEmergencyStopRequested();
}

void GridBackend::flushRecording() {
    QMetaObject::invokeMethod(
        worker_.get(), [this] { worker_->session().flush(); }, Qt::BlockingQueuedConnection);
}

QStringList GridBackend::recordingThreads() {
    QStringList threads;
    QMetaObject::invokeMethod(
        worker_.get(), [&] { threads = worker_->session().writerThreads(); },
        Qt::BlockingQueuedConnection);
    return threads;
}

QStringList GridBackend::checkpointTextThreads() {
    QStringList threads;
    QMetaObject::invokeMethod(
        worker_.get(), [&] { threads = worker_->session().checkpointTextThreads(); },
        Qt::BlockingQueuedConnection);
    return threads;
}

} // namespace coopdyna
