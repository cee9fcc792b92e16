#include "rig/SimulatedRigRunner.h"

#include <algorithm>

namespace coopdyna::rig {

SimulatedRigWorker::SimulatedRigWorker(std::unique_ptr<RigTrialSupervisor> supervisor,
                                       SimulatedRigSettings settings, double timeScale,
                                       double snapshotRate)
    : supervisor_(std::move(supervisor)),
      rig_(std::make_unique<SimulatedRig>(supervisor_->maze(), supervisor_->homes(), settings)),
      loop_(std::make_unique<SimulatedRigLoop>(*rig_, *supervisor_)), timeScale_(timeScale),
      snapshotPeriodMs_(1000.0 / snapshotRate) {
    supervisor_->onLegEnded = [this](const LegRecord& leg) { emit legEnded(leg); };
    supervisor_->onPauseChanged = [this](PauseCause cause) { emit pauseChanged(cause); };
    loop_->setTimeScale(timeScale_);
}

SimulatedRigWorker::~SimulatedRigWorker() = default;

void SimulatedRigWorker::start() {
    wall_.start();
    timer_ = std::make_unique<QTimer>();
    timer_->setInterval(10);
    connect(timer_.get(), &QTimer::timeout, this, &SimulatedRigWorker::tick);
    timer_->start();
}

void SimulatedRigWorker::stop() {
    timer_.reset();
    rig_->stopAll();
}

void SimulatedRigWorker::setTimeScale(double timeScale) {
    timeScale_ = std::max(0.0, timeScale);
    loop_->setTimeScale(timeScale_);
}

// Rig time follows the wall clock times the scale; a tick never runs more than 50 ms of wall time's
// worth, so a slow machine falls behind instead of freezing the thread.
void SimulatedRigWorker::tick() {
    const qint64 nowMs = wall_.elapsed();
    const double wallDelta = std::min(0.05, (nowMs - lastTickMs_) / 1000.0);
    lastTickMs_ = nowMs;
    const bool done = loop_->runUntil(rig_->time() + wallDelta * timeScale_);
    if (done || nowMs - lastSnapshotMs_ >= snapshotPeriodMs_) {
        lastSnapshotMs_ = nowMs;
        RigSnapshot s;
        s.time = rig_->time();
        for (int r = 0; r < rig_->arena().robotCount(); ++r)
            s.truePoses.push_back(rig_->arena().robot(r).pose());
        s.commands = loop_->lastCommands();
        s.contacts = rig_->arena().contacts().size();
        s.pause = supervisor_->pause();
        emit snapshot(s);
    }
    if (done) {
        stop();
        emit finished();
    }
}

SimulatedRigRunner::SimulatedRigRunner(std::unique_ptr<RigTrialSupervisor> supervisor,
                                       SimulatedRigSettings settings, double timeScale,
                                       double snapshotRate, QObject* parent)
    : QObject(parent),
      worker_(new SimulatedRigWorker(std::move(supervisor), settings, timeScale, snapshotRate)) {
    worker_->moveToThread(&thread_);
    connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
    connect(worker_, &SimulatedRigWorker::legEnded, this, &SimulatedRigRunner::legEnded,
            Qt::QueuedConnection);
    connect(worker_, &SimulatedRigWorker::pauseChanged, this, &SimulatedRigRunner::pauseChanged,
            Qt::QueuedConnection);
    connect(worker_, &SimulatedRigWorker::snapshot, this, &SimulatedRigRunner::snapshot,
            Qt::QueuedConnection);
    connect(worker_, &SimulatedRigWorker::finished, this, &SimulatedRigRunner::finished,
            Qt::QueuedConnection);
    thread_.setObjectName(QStringLiteral("engine"));
    thread_.start();
}

SimulatedRigRunner::~SimulatedRigRunner() {
    QMetaObject::invokeMethod(worker_, &SimulatedRigWorker::stop, Qt::BlockingQueuedConnection);
    thread_.quit();
    thread_.wait();
}

void SimulatedRigRunner::start() {
    QMetaObject::invokeMethod(worker_, &SimulatedRigWorker::start, Qt::QueuedConnection);
}

void SimulatedRigRunner::setTimeScale(double timeScale) {
    QMetaObject::invokeMethod(
        worker_, [w = worker_, timeScale] { w->setTimeScale(timeScale); }, Qt::QueuedConnection);
}

} // namespace coopdyna::rig
