#include "RigEngine.h"

#include "HardwareRigSession.h"
#include "SimulatedRigWorker.h"
#include "vision/FrameSource.h"

namespace coopdyna {

RigEngine::RigEngine(RigEngineSettings settings, QObject* parent)
    : QObject(parent), settings_(std::move(settings)) {
    qRegisterMetaType<RigSetup>();
    qRegisterMetaType<EngineState>();
    qRegisterMetaType<TeamSnapshotPtr>();
    qRegisterMetaType<LegRecord>();
    qRegisterMetaType<VideoFrame>();
    if (settings_.hardware) {
        // Same thread: the session's signals are this facade's.
        hardware_ = std::make_unique<HardwareRigSession>(settings_);
        HardwareRigSession* h = hardware_.get();
        connect(h, &HardwareRigSession::stateChanged, this, &RigEngine::setState);
        connect(h, &HardwareRigSession::snapshotReady, this, &RigEngine::snapshotReady);
        connect(h, &HardwareRigSession::frameReady, this, &RigEngine::frameReady);
        connect(h, &HardwareRigSession::legEnded, this, &RigEngine::legEnded);
        connect(h, &HardwareRigSession::runStarted, this, &RigEngine::runStarted);
        connect(h, &HardwareRigSession::sessionResumed, this, &RigEngine::sessionResumed);
        connect(h, &HardwareRigSession::errorOccurred, this, &RigEngine::errorOccurred);
        connect(h, &HardwareRigSession::causeCleared, this, &RigEngine::causeCleared);
        return;
    }
    constexpr auto queued = Qt::QueuedConnection;
    worker_ = new RigWorker(settings_, framePending_);
    worker_->moveToThread(&thread_);
    connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
    connect(worker_, &RigWorker::stateChanged, this, &RigEngine::setState, queued);
    connect(worker_, &RigWorker::snapshotReady, this, &RigEngine::snapshotReady, queued);
    connect(
        worker_, &RigWorker::frameReady, this,
        [this](const QImage& image) {
            framePending_->store(false);
            emit frameReady(image);
        },
        queued);
    connect(worker_, &RigWorker::legEnded, this, &RigEngine::legEnded, queued);
    connect(worker_, &RigWorker::runStarted, this, &RigEngine::runStarted, queued);
    connect(worker_, &RigWorker::sessionResumed, this, &RigEngine::sessionResumed, queued);
    connect(worker_, &RigWorker::errorOccurred, this, &RigEngine::errorOccurred, queued);
    connect(worker_, &RigWorker::causeCleared, this, &RigEngine::causeCleared, queued);
    thread_.setObjectName(QStringLiteral("rig"));
    thread_.start();
}

RigEngine::~RigEngine() {
    hardware_.reset();
    if (!worker_) return;
    QMetaObject::invokeMethod(worker_, &RigWorker::shutdown, Qt::BlockingQueuedConnection);
    thread_.quit();
    thread_.wait();
}

template <typename F> void RigEngine::toWorker(F f) {
    if (worker_)
        QMetaObject::invokeMethod(
            worker_, [w = worker_, f] { f(*w); }, Qt::QueuedConnection);
}

void RigEngine::setState(EngineState state) {
    if (state == state_) return;
    state_ = state;
    emit stateChanged(state);
}

rig::HardwareRig* RigEngine::hardwareRig() const {
    return hardware_ ? &hardware_->rig() : nullptr;
}

void RigEngine::flushRecording() {
    if (hardware_) hardware_->flushRecording();
}

void RigEngine::prepare(const RigSetup& setup) {
    if (hardware_) return hardware_->prepare(setup);
    toWorker([setup](RigWorker& w) { w.prepare(setup); });
}

void RigEngine::start() {
    if (hardware_) return hardware_->start();
    toWorker([](RigWorker& w) { w.start(); });
}

void RigEngine::pause() {
    if (hardware_) return hardware_->pause();
    toWorker([](RigWorker& w) { w.pause(); });
}

void RigEngine::stop() {
    if (hardware_) return hardware_->stop();
    toWorker([](RigWorker& w) { w.stop(); });
}

void RigEngine::emergencyStop() {
    emit emergencyStopRequested();
    if (hardware_) return hardware_->emergencyStop();
    toWorker([](RigWorker& w) { w.emergencyStop(); });
}

void RigEngine::setTimeScale(double timeScale) {
    toWorker([timeScale](RigWorker& w) { w.setTimeScale(timeScale); });
}

void RigEngine::setCalibration(const CameraGroundMap& h) {
    if (hardware_) return hardware_->setCalibration(h);
    toWorker([h](RigWorker& w) { w.setCalibration(h); });
}

void RigEngine::resumeSession(const QString& directory) {
    if (hardware_) return hardware_->resumeSession(directory);
    toWorker([directory](RigWorker& w) { w.resumeSession(directory); });
}

void RigEngine::setCameraGone(bool gone) {
    toWorker([gone](RigWorker& w) { w.setCameraGone(gone); });
}

void RigEngine::setTrackingDropout(int robot, int keepOneIn) {
    toWorker([robot, keepOneIn](RigWorker& w) { w.setTrackingDropout(robot, keepOneIn); });
}

void RigEngine::setLinkCut(bool cut) {
    toWorker([cut](RigWorker& w) { w.setLinkCut(cut); });
}

} // namespace coopdyna
