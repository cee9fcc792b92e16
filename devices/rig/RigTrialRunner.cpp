#include "rig/RigTrialRunner.h"

#include "radio/RadioLink.h"
#include "rig/PoseSource.h"

#include <QLoggingCategory>

Q_LOGGING_CATEGORY(lcRig, "coopdyna.rig")

namespace coopdyna::rig {

RigTrialWorker::RigTrialWorker(std::unique_ptr<RigTrialSupervisor> supervisor, PoseSource& poses,
                               radio::RadioLink& link, RigTrialRunnerSettings settings)
    : supervisor_(std::move(supervisor)), poses_(poses), link_(link), settings_(settings) {
    supervisor_->onLegEnded = [this](const LegRecord& leg) { emit legEnded(leg); };
    supervisor_->onPauseChanged = [this](PauseCause cause) {
        emit pauseChanged(cause); // the cause first, then its text (the owner pairs them)
        reportPause(pauseText(cause));
    };
}

void RigTrialWorker::reportPause(std::string text) {
    lastReported_ = std::move(text);
    const QString reason = QString::fromStdString(lastReported_);
    qCInfo(lcRig) << "trial" << reason;
    emit pauseReported(reason);
}

// A lost robot may be the tracker's miss or the camera's failure: name the camera then.
std::string RigTrialWorker::pauseText(PauseCause cause) const {
    std::string text = supervisor_->pauseReason();
    if (cause == PauseCause::TrackingLost)
        if (const std::string fault = poses_.fault(); !fault.empty()) text += " (" + fault + ")";
    return text;
}

RigTrialWorker::~RigTrialWorker() = default;

void RigTrialWorker::start() {
    clock_.start();
    supervisor_->setControlPeriod(std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(1.0 / settings_.controlRate)));
    timer_ = std::make_unique<QTimer>();
    timer_->setTimerType(Qt::PreciseTimer);
    timer_->setInterval(static_cast<int>(1000.0 / settings_.controlRate));
    connect(timer_.get(), &QTimer::timeout, this, &RigTrialWorker::cycle);
    timer_->start();
}

void RigTrialWorker::cycle() {
    const double now = clock_.elapsed() / 1000.0;
    const auto seen = poses_.poses(now);
    if (!settings_.decide) { // shown only: what the camera sees, every robot at stop
        if (settings_.onCycle)
            settings_.onCycle(
                *supervisor_, seen,
                std::vector<DriveCommand>(supervisor_->robots().size(), DriveCommand::stop()));
        return;
    }
    const auto commands = supervisor_->update(now, seen, link_.isConnected());
    link_.setCommands(commands, poses_.newestFrameNs());
    if (settings_.onCycle) {
        settings_.onCycle(*supervisor_, seen, commands);
        supervisor_->resumePlanning(); // the snapshot read the agents: planning goes on
    }
    // While the pause lasts, each change of its text is reported again: a resumed trial waiting
    // for placement (the operator follows the robots into their cells), and lost robots, whose
    // list grows or shrinks, and whose camera may stop after the tracker first missed a robot
    // (its frames still came then, so the pause did not name it).
    if (const PauseCause cause = supervisor_->pause();
        cause == PauseCause::Placement || cause == PauseCause::TrackingLost) {
        if (std::string reason = pauseText(cause); reason != lastReported_)
            reportPause(std::move(reason));
    } else {
        lastReported_.clear();
    }
    if (supervisor_->finished()) {
        stop();
        emit finished();
    }
}

void RigTrialWorker::setEmergencyStop(bool engaged) {
    supervisor_->setEmergencyStop(engaged);
    link_.setEmergencyStop(engaged);
}

void RigTrialWorker::setOperatorPause(bool paused,
                                      const std::function<void(const RigTrialSupervisor&)>& then) {
    supervisor_->setOperatorPause(paused);
    if (paused)
        link_.setCommands(
            std::vector<DriveCommand>(supervisor_->robots().size(), DriveCommand::stop()));
    if (then) then(*supervisor_);
}

void RigTrialWorker::stop() {
    timer_.reset();
    if (!settings_.decide) return; // it sent nothing
    link_.setCommands(
        std::vector<DriveCommand>(supervisor_->robots().size(), DriveCommand::stop()));
}

RigTrialRunner::RigTrialRunner(std::unique_ptr<RigTrialSupervisor> supervisor, PoseSource& poses,
                               radio::RadioLink& link, RigTrialRunnerSettings settings,
                               QObject* parent)
    : QObject(parent), worker_(new RigTrialWorker(std::move(supervisor), poses, link, settings)) {
    worker_->moveToThread(&thread_);
    connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
    connect(worker_, &RigTrialWorker::legEnded, this, &RigTrialRunner::legEnded,
            Qt::QueuedConnection);
    connect(worker_, &RigTrialWorker::pauseChanged, this, &RigTrialRunner::pauseChanged,
            Qt::QueuedConnection);
    connect(worker_, &RigTrialWorker::pauseReported, this, &RigTrialRunner::pauseReported,
            Qt::QueuedConnection);
    connect(worker_, &RigTrialWorker::finished, this, &RigTrialRunner::finished,
            Qt::QueuedConnection);
    thread_.setObjectName(QStringLiteral("engine"));
    thread_.start();
}

RigTrialRunner::~RigTrialRunner() {
    QMetaObject::invokeMethod(worker_, &RigTrialWorker::stop, Qt::BlockingQueuedConnection);
    thread_.quit();
    thread_.wait();
}

void RigTrialRunner::setEmergencyStop(bool engaged) {
    QMetaObject::invokeMethod(
        worker_, [w = worker_, engaged] { w->setEmergencyStop(engaged); }, Qt::QueuedConnection);
}

void RigTrialRunner::withSupervisor(std::function<void(RigTrialSupervisor&)> f) {
    QMetaObject::invokeMethod(
        worker_, [w = worker_, f = std::move(f)] { w->withSupervisor(f); }, Qt::QueuedConnection);
}

void RigTrialRunner::setOperatorPause(bool paused,
                                      std::function<void(const RigTrialSupervisor&)> then) {
    QMetaObject::invokeMethod(
        worker_,
        [w = worker_, paused, then = std::move(then)] { w->setOperatorPause(paused, then); },
        Qt::QueuedConnection);
}

void RigTrialRunner::stopThen(std::function<void(const RigTrialSupervisor&)> then) {
    QMetaObject::invokeMethod(
        worker_,
        [w = worker_, then = std::move(then)] {
            w->stop();
            if (then) then(w->supervisor());
        },
        Qt::QueuedConnection);
}

void RigTrialRunner::start() {
    QMetaObject::invokeMethod(worker_, &RigTrialWorker::start, Qt::QueuedConnection);
}

} // namespace coopdyna::rig
