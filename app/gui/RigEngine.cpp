#include "RigEngine.h"

#include "RecorderThread.h"
#include "RigSnapshot.h"
#include "SessionRecorder.h"
#include "SessionResume.h"
#include "SimulatedStationRig.h"
#include "experiment/Checkpoint.h"
#include "files/ExperimentCheckpointFile.h"
#include "rig/HardwareRig.h"

#include <QCoreApplication>
#include <QDir>
#include <QLoggingCategory>

Q_LOGGING_CATEGORY(lcRigSession, "coopdyna.gui.rig")

namespace coopdyna {

RigEngine::RigEngine(RigEngineSettings settings, QObject* parent)
    : QObject(parent), settings_(std::move(settings)), timeScale_(settings_.timeScale) {
    qRegisterMetaType<RigSetup>();
    qRegisterMetaType<EngineState>();
    qRegisterMetaType<TeamSnapshotPtr>();
    qRegisterMetaType<LegRecord>();
    qRegisterMetaType<VideoFrame>();
    if (settings_.hardware) {
        rig::HardwareRigSettings h;
        h.camera = settings_.camera;
        h.serial = settings_.serial;
        h.baud = settings_.baud;
        h.markers = settings_.markers;
        h.staleAfter = 0.5; // a pose older than half a second is lost: the trial pauses
        rig_ = std::make_unique<rig::HardwareRig>(h);
        timeScale_ = 1.0;
    } else {
        SimulatedStationRigSettings s;
        s.robots = settings_.robots;
        s.markers = settings_.markers;
        s.baud = settings_.baud;
        s.timeScale = settings_.timeScale;
        s.trackingRate = settings_.trackingRate;
        auto sim = std::make_unique<SimulatedStationRig>(s);
        sim_ = sim.get();
        rig_ = std::move(sim);
    }
    connectRig();
}

RigEngine::RigEngine(RigEngineSettings settings, std::unique_ptr<rig::Rig> rig, QObject* parent)
    : QObject(parent), settings_(std::move(settings)), rig_(std::move(rig)) {
    qRegisterMetaType<EngineState>();
    qRegisterMetaType<TeamSnapshotPtr>();
    qRegisterMetaType<LegRecord>();
    settings_.hardware = false;
    connectRig();
}

RigEngine::~RigEngine() {
    blockSignals(true); // the window that listens is being destroyed
    if (resumeReader_) resumeReader_->wait();
    if (state_ == EngineState::Running || state_ == EngineState::Paused) stop();
    rig_.reset(); // the robots get stop; every rig thread ends (the last look included)
    // The stop's last look (its events.log line and checkpoint) was queued here: recorded now.
    QCoreApplication::sendPostedEvents(this, QEvent::MetaCall);
    recorder_.reset();
}

rig::HardwareRig* RigEngine::hardwareRig() const {
    return qobject_cast<rig::HardwareRig*>(rig_.get());
}

void RigEngine::setState(EngineState state) {
    if (state == state_) return;
    state_ = state;
    shownState_->store(state);
    qCInfo(lcRigSession) << "state" << engineStateName(state);
    emit stateChanged(state);
}

void RigEngine::reportOnce(RunCause cause, const QString& message) {
    if (reported_.contains(cause)) return;
    reported_ << cause;
    qCWarning(lcRigSession).noquote() << runCauseKey(cause) << message;
    emit errorOccurred(cause, message);
}

void RigEngine::record(const SessionEvent& event) {
    if (recorder_) recorder_->post([event](SessionRecorder& r) { return r.recordEvent(event); });
}

void RigEngine::flushRecording() {
    if (recorder_) recorder_->flush();
}

void RigEngine::postCheckpoint(int run, long trial, std::shared_ptr<const std::string> text,
                               bool last) {
    if (!recorder_ || run != run_ || (trial != trial_ && !last) || !setup_) return;
    recorder_->post([run, config = setup_->trial.config, text](SessionRecorder& r) {
        return r.writeCheckpoint(run, config, *text, SessionKind::Rig);
    });
}

void RigEngine::prepare(const RigSetup& setup) {
    if (state_ == EngineState::Running || state_ == EngineState::Paused) return;
    const bool same = setup_ && setup_->trial.maze == setup.trial.maze &&
                      setup_->trial.config.robots == setup.trial.config.robots;
    setup_ = setup;
    if (!sim_ || (same && state_ != EngineState::Idle)) return;
    const TrialSetup& t = setup.trial;
    try {
        auto shown = std::make_unique<rig::RigTrialSupervisor>(
            t.maze, t.config, settings_.robots.controller, std::max(run_, 1));
        const CameraGroundMap h =
            setup.calibration ? *setup.calibration : *sim_->ownCalibration(t.maze);
        if (const QString e = sim_->show(std::move(shown), h, observer(false)); !e.isEmpty())
            emit errorOccurred(RunCause::Setup, tr("Cannot run on the rig: %1").arg(e));
    } catch (const std::exception& e) {
        emit errorOccurred(RunCause::Setup,
                           tr("Cannot run on the rig: %1").arg(QString::fromUtf8(e.what())));
    }
}

void RigEngine::start() {
    if (state_ == EngineState::Running) return;
    if (state_ == EngineState::Paused && rig_->canPause()) {
        rig_->setPaused(false);
        record(sessionEvent(SessionEventType::Resumed, RunCause::OperatorPause, tr("resumed")));
        setState(EngineState::Running);
        return;
    }
    startTrial(nullptr);
}

void RigEngine::pause() {
    if (state_ != EngineState::Running) return;
    if (!rig_->canPause()) { // the hardware rig: Pause stops the run
        stopTrial(RunCause::HardwarePause);
        return setState(EngineState::Stopped);
    }
    rig_->setPaused(true, lastLook(SessionEventType::Paused, RunCause::OperatorPause));
    setState(EngineState::Paused);
}

void RigEngine::stop() {
    if (state_ != EngineState::Running && state_ != EngineState::Paused) return;
    stopTrial(RunCause::OperatorStop);
    setState(EngineState::Stopped);
}

void RigEngine::emergencyStop() {
    emit emergencyStopRequested();
    // Straight to the radio thread (stop frames to all robots) and to the supervisor.
    rig_->setEmergencyStop(true);
    qCWarning(lcRigSession) << "E-STOP";
    record(sessionEvent(SessionEventType::Stopped, RunCause::EmergencyStop, tr("E-STOP")));
    setState(EngineState::EmergencyStopped);
}

void RigEngine::setTimeScale(double timeScale) {
    if (!sim_) return;
    timeScale_ = std::clamp(timeScale, 0.01, 100.0);
    rig_->setTimeScale(timeScale_);
}

void RigEngine::setCalibration(const CameraGroundMap& h) {
    if (setup_) setup_->calibration = h;
    rig_->setCalibration(h);
}

void RigEngine::setCameraGone(bool gone) {
    if (sim_) sim_->setCameraGone(gone);
}

void RigEngine::setLinkCut(bool cut) {
    if (sim_) sim_->setLinkCut(cut);
}

void RigEngine::setTrackingDropout(int robot, int keepOneIn) {
    if (sim_) sim_->setTrackingDropout(robot, keepOneIn);
}

// On the rig's thread once the robots have stop: the decision the trial ended at, and a checkpoint
// when no drive is active (mid-drive the previous checkpoint stands).
std::function<void(const rig::RigTrialSupervisor&)> RigEngine::lastLook(SessionEventType type,
                                                                        RunCause cause) {
    return [this, type, cause, run = run_, trial = trial_,
            recording = recorder_ != nullptr](const rig::RigTrialSupervisor& s) {
        std::shared_ptr<const std::string> text;
        if (recording && s.betweenSteps() && !s.awaitingPlacement())
            text = std::make_shared<const std::string>(writeCheckpoint(s.team()));
        QMetaObject::invokeMethod(
            this,
            [this, type, cause, run, trial, text, ticks = s.ticks()] {
                if (run != run_) return;
                const QString verb =
                    type == SessionEventType::Paused ? tr("paused") : tr("stopped");
                record(sessionEvent(type, cause, tr("%1 at decision %2").arg(verb).arg(ticks))
                           .with("decision", ticks));
                if (text) postCheckpoint(run, trial, text, true);
            },
            Qt::QueuedConnection);
    };
}

// Ends the trial without waiting: the rig stops the robots on its own threads. What the rig thread
// still queues for it is dropped (snapshots, checkpoints: trial_ moves on), but its last look.
void RigEngine::stopTrial(std::optional<RunCause> cause) {
    trialActive_ = false;
    rig_->stopTrial(cause ? lastLook(SessionEventType::Stopped, *cause)
                          : std::function<void(const rig::RigTrialSupervisor&)>{});
    ++trial_;
}

void RigEngine::resumeSession(const QString& directory) {
    if (state_ == EngineState::Running || state_ == EngineState::Paused) {
        emit errorOccurred(RunCause::Resume,
                           tr("Cannot resume %1: a run is going; stop it first").arg(directory));
        return;
    }
    if (resumeReader_ && !resumeReader_->isFinished()) {
        emit errorOccurred(RunCause::Resume,
                           tr("Cannot resume %1: a resume is being read").arg(directory));
        return;
    }
    if (resumeReader_) resumeReader_->wait();
    // A checkpoint is a few kilobytes to a few megabytes: read and checked on a reader thread;
    // nothing moves until it is back here.
    resumeReader_.reset(QThread::create([this, directory] {
        QString error;
        std::optional<SessionResume> loaded = loadSessionResume(directory, error, SessionKind::Rig);
        auto resume = loaded ? std::make_shared<SessionResume>(std::move(*loaded)) : nullptr;
        const QString reader = QThread::currentThread()->objectName();
        QMetaObject::invokeMethod(
            this,
            [this, directory, resume, error, reader] {
                resumeReadThread_ = reader;
                finishResume(directory, resume, error);
            },
            Qt::QueuedConnection);
    }));
    resumeReader_->setObjectName(QStringLiteral("resume-reader"));
    resumeReader_->start();
}

void RigEngine::finishResume(const QString& directory, std::shared_ptr<SessionResume> resume,
                             const QString& error) {
    if (!resume) {
        emit errorOccurred(RunCause::Resume, tr("Cannot resume: %1").arg(error));
        return;
    }
    if (state_ == EngineState::Running || state_ == EngineState::Paused) {
        emit errorOccurred(RunCause::Resume,
                           tr("Cannot resume %1: a run is going; stop it first").arg(directory));
        return;
    }
    const std::optional<RigSetup> previous = setup_;
    if (!setup_) setup_.emplace();
    setup_->trial = TrialSetup{resume->maze, resume->config, directory};
    // A camera with its own calibration (the simulated one) frames the session's maze itself (an
    // operator's calibration was of another); the hardware rig keeps the one it was set up with.
    if (rig_->ownCalibration(resume->maze)) setup_->calibration.reset();
    startTrial(resume.get());
    if (state_ != EngineState::Running && state_ != EngineState::Finished) setup_ = previous;
}

// The supervisor on the rig's thread; its cycle observer publishes snapshots at most 30 times a
// second and checkpoints between steps.
void RigEngine::startTrial(const SessionResume* resume) {
    if (state_ == EngineState::Running) return;
    if (!setup_) {
        emit errorOccurred(RunCause::Setup,
                           tr("Nothing to run: no maze and parameters were given"));
        return;
    }
    const TrialSetup& t = setup_->trial;
    if (const QString problem = checkTrialSetup(t.maze, t.config); !problem.isEmpty()) {
        emit errorOccurred(RunCause::Setup, tr("Cannot start: %1").arg(problem));
        return;
    }
    const std::optional<CameraGroundMap> calibration =
        setup_->calibration ? setup_->calibration : rig_->ownCalibration(t.maze);
    if (!calibration) {
        emit errorOccurred(RunCause::Setup,
                           tr("Cannot start on the hardware rig: no calibration (give "
                              "--calibration FILE or calibrate)"));
        return;
    }
    if (static_cast<int>(settings_.markers.robots.size()) < t.config.robots) {
        emit errorOccurred(RunCause::Setup, tr("Cannot start: the markers describe only %1 robots")
                                                .arg(settings_.markers.robots.size()));
        return;
    }
    // A stopped trial's last look was taken at its stop; an E-stopped or finished one has none.
    stopTrial(std::nullopt);
    std::unique_ptr<rig::RigTrialSupervisor> supervisor;
    try {
        supervisor = std::make_unique<rig::RigTrialSupervisor>(
            t.maze, t.config, settings_.robots.controller, resume ? resume->run : run_ + 1);
        // Resumed: the simulated rig puts every robot in its checkpoint cell; on the hardware rig
        // no robot drives until every one stands there (docs/rig.md).
        if (resume)
            supervisor->restore(resume->checkpointText, resume->checkpointSource,
                                !rig_->placesRobots());
    } catch (const std::exception& e) {
        emit errorOccurred(resume ? RunCause::Resume : RunCause::Setup,
                           tr("Cannot run on the rig: %1").arg(QString::fromUtf8(e.what())));
        return;
    }
    if (resume) {
        try {
            cutLegsCsv(QDir(resume->directory).filePath(QStringLiteral("legs.csv")),
                       resume->legsBytes);
        } catch (const std::exception& e) {
            emit errorOccurred(RunCause::Resume,
                               tr("Cannot resume: %1").arg(QString::fromStdString(e.what())));
            return;
        }
        run_ = resume->run;
        recorder_.reset(); // reopened below on the cut legs.csv
    } else {
        ++run_;
    }
    reported_.clear();
    rigPause_.reset();
    radioMessage_.clear();

    // The recorder writes on its own thread, in the order of the posts: the legs, events and
    // checkpoints of this run, none on the UI thread.
    if (t.recordDirectory.isEmpty()) {
        recorder_.reset();
    } else if (!recorder_ || recorder_->directory() != t.recordDirectory) {
        recorder_ = std::make_unique<RecorderThread>(t.recordDirectory);
        connect(recorder_.get(), &RecorderThread::failed, this, [this](const QString& e) {
            reportOnce(RunCause::Recording, tr("Recording failed (the run goes on): %1").arg(e));
        });
    }
    const QString rigName = sim_ ? tr("simulated rig") : tr("hardware rig");
    if (recorder_ && resume) {
        recorder_->post([capped = resume->cappedLegs](SessionRecorder& r) {
            r.setCappedLegs(capped);
            return QString();
        });
        record(sessionEvent(SessionEventType::SessionResumed, std::nullopt,
                            tr("run %1 resumed on the %2 from its checkpoint at decision %3 "
                               "(legs.csv keeps %4 rows)%5")
                                .arg(run_)
                                .arg(rigName)
                                .arg(supervisor->ticks())
                                .arg(resume->csvRows)
                                .arg(rig_->placesRobots()
                                         ? QString()
                                         : tr("; waiting until every robot is in its checkpoint "
                                              "cell")))
                   .with("run", run_)
                   .with("decision", supervisor->ticks())
                   .with("rows", resume->csvRows)
                   .with("runner", sim_ ? "sim" : "hardware"));
    } else if (recorder_) {
        recorder_->post(
            [run = run_, maze = t.maze, config = t.config, calibration = setup_->calibrationJson,
             event = sessionEvent(SessionEventType::Rig, std::nullopt,
                                  tr("rig: %1").arg(rig_->describe()))
                         .with("runner", sim_ ? "sim" : "hardware")](SessionRecorder& r) {
                QString e = r.beginRun(run, maze, config);
                if (e.isEmpty()) e = writeCalibration(r.directory(), run, calibration);
                if (e.isEmpty()) e = r.recordEvent(event);
                return e;
            });
    }
    checkpointDue_->store(false);
    const long decisions = supervisor->ticks();
    if (resume && supervisor->finished()) {
        emit sessionResumed(setup_->trial, run_, decisions);
        for (const LegRecord& leg : resume->keptLegs)
            if (leg.run == run_) emit legEnded(leg);
        emit runStarted(run_, recorder_ ? recorder_->directory() : QString());
        record(sessionEvent(SessionEventType::Finished, RunCause::Finished,
                            tr("run %1 had finished: nothing to continue").arg(run_))
                   .with("run", run_));
        setState(EngineState::Finished);
        return;
    }
    // The start of the run is a consistency point (no drive yet).
    if (recorder_ && !resume)
        postCheckpoint(run_, trial_,
                       std::make_shared<const std::string>(writeCheckpoint(supervisor->team())),
                       false);
    const QString problem =
        rig_->startTrial(std::move(supervisor), *calibration, observer(recorder_ != nullptr));
    if (!problem.isEmpty()) {
        emit errorOccurred(RunCause::Setup, tr("Cannot start: %1").arg(problem));
        return;
    }
    trialActive_ = true;
    setState(EngineState::Running);
    if (resume) {
        emit sessionResumed(setup_->trial, run_, decisions);
        for (const LegRecord& leg : resume->keptLegs)
            if (leg.run == run_) emit legEnded(leg); // the learning curves start where the run was
    }
    emit runStarted(run_, recorder_ ? recorder_->directory() : QString());
}

} // namespace coopdyna
