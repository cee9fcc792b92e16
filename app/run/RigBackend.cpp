#include "RigBackend.h"

#include "RigSnapshot.h"
#include "SimulatedStationRig.h"
#include "files/RecordingFile.h"
#include "files/SessionRecorder.h"
#include "files/SessionResume.h"
#include "rig/HardwareRig.h"
#include "rig/RigRecording.h"

#include <QCoreApplication>
#include <QLoggingCategory>

Q_LOGGING_CATEGORY(lcRigSession, "coopdyna.gui.rig")

namespace coopdyna {

RigBackend::RigBackend(RigBackendSettings settings, QObject* parent)
    : RunBackend(parent), settings_(std::move(settings)),
      session_(new RunLedger(SessionKind::Rig, this)), timeScale_(settings_.timeScale) {
    connect(session_, &RunLedger::errorOccurred, this, &RigBackend::errorOccurred);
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

RigBackend::RigBackend(RigBackendSettings settings, std::unique_ptr<rig::Rig> rig, QObject* parent)
    : RunBackend(parent), settings_(std::move(settings)), rig_(std::move(rig)),
      session_(new RunLedger(SessionKind::Rig, this)) {
    connect(session_, &RunLedger::errorOccurred, this, &RigBackend::errorOccurred);
    qRegisterMetaType<EngineState>();
    qRegisterMetaType<TeamSnapshotPtr>();
    qRegisterMetaType<LegRecord>();
    settings_.hardware = false;
    connectRig();
}

RigBackend::~RigBackend() {
    blockSignals(true); // the window that listens is being destroyed
    session_->blockSignals(true);
    if (state_ == EngineState::Running || state_ == EngineState::Paused) stopNow();
    // The stop's last look runs on the rig's thread: the legs that ended before it (queued to the
    // rig), then its events.log line and checkpoint (queued here) are recorded now, in that order.
    rig_->waitForStop();
    QCoreApplication::sendPostedEvents(rig_.get(), QEvent::MetaCall);
    QCoreApplication::sendPostedEvents(this, QEvent::MetaCall);
    rig_.reset(); // the robots get stop; every rig thread ends
    session_->close();
}

BackendTraits RigBackend::traits() const {
    BackendTraits t;
    t.title = settings_.hardware ? tr("hardware rig") : tr("simulated rig");
    if (settings_.hardware)
        t.devices = tr("camera %1, radio %2").arg(settings_.camera, settings_.serial);
    t.sessionKind = SessionKind::Rig;
    t.pointName = QStringLiteral("decision");
    t.speed = settings_.hardware ? BackendTraits::Speed::RealTime : BackendTraits::Speed::TimeScale;
    t.camera = true;
    t.simulatedCamera = !settings_.hardware;
    t.acceptsTrackedCells = true;
    t.planningAuto = true;
    t.maxRobots = static_cast<int>(settings_.markers.robots.size());
    return t;
}

rig::HardwareRig* RigBackend::hardwareRig() const {
    return qobject_cast<rig::HardwareRig*>(rig_.get());
}

void RigBackend::setState(EngineState state) {
    if (state == state_) return;
    state_ = state;
    shownState_->store(state);
    qCInfo(lcRigSession) << "state" << engineStateName(state);
    emit stateChanged(state);
    // Out of a running trial its snapshots no longer name a link that is down: said again here.
    if (state != EngineState::Running && !radioMessage_.isEmpty()) {
        session_->clearReported(RunCause::LinkLost);
        reportLinkDown();
    }
}

void RigBackend::flushRecording() {
    session_->flush();
}

void RigBackend::prepare(const RigSetup& setup) {
    if (state_ == EngineState::Running || state_ == EngineState::Paused) return;
    const bool same = setup_ && setup_->trial.maze == setup.trial.maze &&
                      setup_->trial.config.robots == setup.trial.config.robots;
    setup_ = setup;
    if (same && state_ != EngineState::Idle) return;
    const TrialSetup& t = setup.trial;
    // The hardware rig needs the operator's calibration to know where a marker stands on the
    // floor: until there is one, nothing is shown (a calibration's preview shows it).
    const std::optional<CameraGroundMap> h =
        setup.calibration ? setup.calibration : rig_->ownCalibration(t.maze);
    if (!h) return;
    try {
        auto shown = std::make_unique<rig::RigTrialSupervisor>(
            t.maze, t.config, settings_.robots.controller, std::max(session_->run(), 1));
        // Either rig: the robots as it sees them, before Start (issue 27: the hardware rig showed
        // none until a trial ran); the snapshots come from the same cycle observer as a trial's.
        if (const QString e = rig_->show(std::move(shown), *h, observer(false)); !e.isEmpty())
            emit errorOccurred(RunCause::Setup, tr("Cannot run on the rig: %1").arg(e));
    } catch (const std::exception& e) {
        emit errorOccurred(RunCause::Setup,
                           tr("Cannot run on the rig: %1").arg(QString::fromUtf8(e.what())));
    }
}

void RigBackend::start() {
    if (state_ == EngineState::Running || latched_) return; // a latched E-STOP is released only
    if (state_ == EngineState::Paused && rig_->canPause()) {
        rig_->setPaused(false);
        record(sessionEvent(SessionEventType::Resumed, RunCause::OperatorPause, tr("resumed")));
        setState(EngineState::Running);
        return;
    }
    startTrial(nullptr);
}

void RigBackend::pause() {
    if (state_ != EngineState::Running || stopPending_) return; // a stopping run only ends
    if (!rig_->canPause()) { // a rig that can neither freeze nor hold its robots: Pause stops
        stopTrial(RunCause::HardwarePause);
        return setState(EngineState::Stopped);
    }
    rig_->setPaused(true, lastLook(SessionEventType::Paused, RunCause::OperatorPause));
    setState(EngineState::Paused);
}

void RigBackend::stop() {
    if (state_ != EngineState::Running && state_ != EngineState::Paused && !latched_) return;
    // Stop ends the run once the drives under way have arrived and been learned (issue 27: a run
    // stopped at decision N resumes at N, with every robot in its cell); the cycle observer sees
    // the team held there, or held by anything else, and finishStop ends the trial. A second Stop,
    // a paused or latched run, or a rig that cannot hold ends it at once.
    if (state_ == EngineState::Running && !latched_ && trialActive_ && !stopPending_ &&
        rig_->stopsAtStepEnd()) {
        stopPending_ = true;
        stopAtStep_->store(session_->trial());
        rig_->withSupervisor([](rig::RigTrialSupervisor& s) { s.setHoldBeforeDecision(true); });
        return;
    }
    stopNow();
}

void RigBackend::stopNow() {
    stopPending_ = false;
    stopAtStep_->store(-1);
    latched_ = false;
    stopTrial(RunCause::OperatorStop);
    setState(EngineState::Stopped);
}

void RigBackend::finishStop(long trial) {
    if (!stopPending_ || trial != session_->trial() || !trialActive_) return;
    stopNow();
}

void RigBackend::emergencyStop() {
    emit emergencyStopRequested();
    // Straight to the radio thread (stop frames to all robots) and to the supervisor.
    rig_->setEmergencyStop(true);
    qCWarning(lcRigSession) << "E-STOP";
    if (state_ == EngineState::EmergencyStopped) return; // latched already
    // The E-STOP latches (issue 27): a trial going or paused is held (the robots stopped, the
    // radio sending stops, the supervisor paused with the cause) until released or stopped.
    latched_ = trialActive_;
    stateBeforeStop_ = state_;
    if (latched_)
        record(sessionEvent(SessionEventType::Paused, RunCause::EmergencyStop,
                            tr("E-STOP: the run is held until the E-STOP is released")));
    else
        record(sessionEvent(SessionEventType::Stopped, RunCause::EmergencyStop, tr("E-STOP")));
    setState(EngineState::EmergencyStopped);
}

void RigBackend::releaseEmergencyStop() {
    if (state_ != EngineState::EmergencyStopped) return;
    rig_->setEmergencyStop(false); // the radio sends commands again, the supervisor goes on
    if (!latched_) return setState(stateBeforeStop_);
    latched_ = false;
    record(sessionEvent(SessionEventType::Resumed, RunCause::EmergencyStop,
                        tr("E-STOP released: the run goes on")));
    setState(EngineState::Running);
}

void RigBackend::setTimeScale(double timeScale) {
    if (!sim_) return;
    timeScale_ = std::clamp(timeScale, 0.01, 100.0);
    rig_->setTimeScale(timeScale_);
}

void RigBackend::setCalibration(const CameraGroundMap& h) {
    if (setup_) setup_->calibration = h;
    rig_->setCalibration(h);
}

void RigBackend::setCameraGone(bool gone) {
    if (sim_) sim_->setCameraGone(gone);
}

void RigBackend::setLinkCut(bool cut) {
    if (sim_) sim_->setLinkCut(cut);
}

void RigBackend::setTrackingDropout(int robot, int keepOneIn) {
    if (sim_) sim_->setTrackingDropout(robot, keepOneIn);
}

// On the rig's thread once the robots have stop: the decision the trial ended at, and a checkpoint
// when no drive is active (mid-drive the previous checkpoint stands).
std::function<void(const rig::RigTrialSupervisor&)> RigBackend::lastLook(SessionEventType type,
                                                                         RunCause cause) {
    return [this, type, cause, run = session_->run(), trial = session_->trial(),
            recording = session_->recording(),
            boundary = boundary_](const rig::RigTrialSupervisor& s) {
        CheckpointTextPtr text;
        if (recording && s.betweenSteps() && !s.awaitingPlacement()) {
            text = checkpointText(s.team());
        } else if (recording && !s.awaitingPlacement()) {
            // Mid-drive: the team right before the decision being driven (no leg ends between
            // it and now: the steps are learned when the last drive arrives).
            const std::lock_guard lock(boundary->mutex);
            if (boundary->text && boundary->ticks == s.ticks() - 1) text = boundary->text;
        }
        std::string records; // recording.log's records so far (a pause: the run goes on after)
        if (rig::RigRecording* tap = rig::RigRecording::of(s)) {
            tap->atEnd(s);
            records = tap->take();
        }
        QMetaObject::invokeMethod(
            this,
            [this, type, cause, run, trial, text, ticks = s.ticks(), records] {
                session_->recordDecisions(records);
                if (run != session_->run()) return;
                const QString verb =
                    type == SessionEventType::Paused ? tr("paused") : tr("stopped");
                record(sessionEvent(type, cause, tr("%1 at decision %2").arg(verb).arg(ticks))
                           .with("decision", ticks));
                session_->postCheckpoint(run, trial, text, true);
            },
            Qt::QueuedConnection);
    };
}

// Ends the trial without waiting: the rig stops the robots on its own threads. What the rig thread
// still queues for it is dropped (snapshots, checkpoints: the trial moves on), but its last look.
void RigBackend::stopTrial(std::optional<RunCause> cause) {
    trialActive_ = false;
    rig_->stopTrial(cause ? lastLook(SessionEventType::Stopped, *cause)
                          : std::function<void(const rig::RigTrialSupervisor&)>{});
    session_->nextTrial();
}

void RigBackend::changeMaze(const MazeChangeRequest& request) {
    if (!trialActive_) {
        emit mazeChangeRefused(tr("no run is going"), request.maze);
        return;
    }
    const std::lock_guard lock(changes_->mutex);
    changes_->schedule.request(request, std::nullopt);
}

void RigBackend::acceptTrackedCells() {
    if (!trialActive_) {
        emit errorOccurred(RunCause::Placement, tr("No trial waits for its robots"));
        return;
    }
    rig_->withSupervisor([this, run = session_->run()](rig::RigTrialSupervisor& s) {
        QStringList moved;
        QString error;
        try {
            for (const std::string& m : s.acceptTrackedCells())
                moved << QString::fromStdString(m);
        } catch (const std::invalid_argument& e) {
            error = QString::fromUtf8(e.what());
        }
        QMetaObject::invokeMethod(
            this,
            [this, run, moved, error, decision = s.ticks()] {
                if (run != session_->run()) return;
                if (!error.isEmpty()) {
                    emit errorOccurred(RunCause::Placement,
                                       tr("Cannot go on from where the robots are: %1").arg(error));
                    return;
                }
                record(sessionEvent(SessionEventType::PlacementAccepted, RunCause::Placement,
                                    tr("the agents go on from where the camera sees the robots: "
                                       "%1")
                                        .arg(moved.isEmpty() ? tr("none moved")
                                                             : moved.join(QStringLiteral("; "))))
                           .with("decision", decision)
                           .with("moved", static_cast<long long>(moved.size())));
                emit placementAccepted(moved);
            },
            Qt::QueuedConnection);
    });
}

void RigBackend::attachBeforeDecision(rig::RigTrialSupervisor& supervisor,
                                      const SessionResume* resume) {
    {
        const std::lock_guard lock(changes_->mutex);
        changes_->schedule.clear();
        if (resume) changes_->schedule.setReplay(resume->mazeChanges);
    }
    boundary_ = std::make_shared<BoundaryCheckpoint>(); // none of an earlier trial's
    const bool recording = resume || !setup_->trial.recordDirectory.isEmpty();
    supervisor.beforeDecision = [this, changes = changes_, boundary = boundary_, recording,
                                 run = resume ? resume->run
                                              : session_->run() + 1](rig::RigTrialSupervisor& s) {
        // Every robot stands in its cell: the team's state before this decision, kept so that a
        // stop mid-drive is checkpointed here (small teams: a few kB, tens of microseconds).
        if (recording && !s.awaitingPlacement()) {
            const std::lock_guard lock(boundary->mutex);
            if (boundary->lastBytes <= kRigBoundaryCheckpointBytes) {
                boundary->text = checkpointText(s.team());
                boundary->ticks = s.ticks();
                boundary->lastBytes = boundary->text->text.size();
            } else {
                boundary->text.reset();
            }
        }
        MazeChangeSchedule::Outcome done;
        {
            const std::lock_guard lock(changes->mutex);
            done = changes->schedule.applyDue(s.team(), true,
                                              [&s](const Maze& next) { s.changeMaze(next); });
        }
        if (!done.applied && done.refused.isEmpty() && done.replayError.isEmpty()) return;
        QMetaObject::invokeMethod(
            this,
            [this, done, run, decision = s.ticks(), world = s.maze()] {
                if (run != session_->run()) return; // an earlier run's
                if (!done.replayError.isEmpty())
                    emit errorOccurred(RunCause::Resume, done.replayError);
                if (!done.refused.isEmpty()) emit mazeChangeRefused(done.refused, world);
                if (!done.applied) return;
                record(mazeChangedEvent(*done.applied, done.timing, QStringLiteral("decision"),
                                        decision));
                emit mazeChangeApplied(decision, mazeChangeText(*done.applied));
            },
            Qt::QueuedConnection);
    };
}

void RigBackend::resumeSession(const QString& directory) {
    if (state_ == EngineState::Running || state_ == EngineState::Paused) {
        emit errorOccurred(RunCause::Resume,
                           tr("Cannot resume %1: a run is going; stop it first").arg(directory));
        return;
    }
    // Read and checked on the resume-reader thread; nothing moves until it is back here.
    const bool reading = session_->readResume(
        directory, [this, directory](std::shared_ptr<SessionResume> resume, const QString& error) {
            finishResume(directory, std::move(resume), error);
        });
    if (!reading)
        emit errorOccurred(RunCause::Resume,
                           tr("Cannot resume %1: a resume is being read").arg(directory));
}

void RigBackend::finishResume(const QString& directory, std::shared_ptr<SessionResume> resume,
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
void RigBackend::startTrial(const SessionResume* resume) {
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
    // A new run is the operator's deliberate start: an E-STOP of a stopped run is over with it.
    rig_->setEmergencyStop(false);
    std::unique_ptr<rig::RigTrialSupervisor> supervisor;
    try {
        supervisor =
            std::make_unique<rig::RigTrialSupervisor>(t.maze, t.config, settings_.robots.controller,
                                                      resume ? resume->run : session_->run() + 1);
        // Resumed: the simulated rig puts every robot in its checkpoint cell; on the hardware rig
        // no robot drives until every one stands there (docs/rig.md).
        if (resume) {
            supervisor->restore(resume->checkpointText, resume->checkpointSource,
                                !rig_->placesRobots());
            setup_->trial.maze = supervisor->maze(); // with the changes up to the checkpoint
        }
        attachBeforeDecision(*supervisor, resume);
    } catch (const std::exception& e) {
        emit errorOccurred(resume ? RunCause::Resume : RunCause::Setup,
                           tr("Cannot run on the rig: %1").arg(QString::fromUtf8(e.what())));
        return;
    }
    rigPause_.reset();
    // The recorder writes on its own thread, in the order of the posts: the legs, events and
    // checkpoints of this run, none on the UI thread.
    const QString rigName = sim_ ? tr("simulated rig") : tr("hardware rig");
    if (resume) {
        const QString problem = session_->continueRun(
            *resume,
            sessionEvent(SessionEventType::SessionResumed, std::nullopt,
                         tr("run %1 resumed on the %2 from its checkpoint at decision %3 "
                            "(legs.csv keeps %4 rows)%5")
                             .arg(resume->run)
                             .arg(rigName)
                             .arg(supervisor->ticks())
                             .arg(resume->csvRows)
                             .arg(rig_->placesRobots()
                                      ? QString()
                                      : tr("; waiting until every robot is in its checkpoint "
                                           "cell")))
                .with("run", resume->run)
                .with("decision", supervisor->ticks())
                .with("rows", resume->csvRows)
                .with("runner", sim_ ? "sim" : "hardware"));
        if (!problem.isEmpty()) {
            emit errorOccurred(RunCause::Resume, problem);
            return;
        }
    } else {
        // The start of the run is a consistency point (no drive yet): its checkpoint, of the same
        // fresh team, is made on the recorder thread (megabytes for a big team).
        session_->beginRun(
            t, [run = session_->run() + 1, calibration = setup_->calibrationJson,
                event = sessionEvent(SessionEventType::Rig, std::nullopt,
                                     tr("rig: %1").arg(rig_->describe()))
                            .with("runner", sim_ ? "sim" : "hardware")](SessionRecorder& r) {
                QString e = writeCalibration(r.directory(), run, calibration);
                if (e.isEmpty()) e = r.recordEvent(event);
                return e;
            });
    }
    const int run = session_->run();
    checkpointDue_->store(false);
    const long decisions = supervisor->ticks();
    if (resume && supervisor->finished()) {
        emit sessionResumed(setup_->trial, run, decisions);
        for (const LegRecord& leg : resume->keptLegs)
            if (leg.run == run) emit legEnded(leg);
        emit runStarted(run, session_->directory());
        record(sessionEvent(SessionEventType::Finished, RunCause::Finished,
                            tr("run %1 had finished: nothing to continue").arg(run))
                   .with("run", run));
        setState(EngineState::Finished);
        return;
    }
    if (session_->recording()) // recording.log, fed on the rig's thread (docs/recording.md)
        rig::RigRecording::attach(*supervisor, run, recordingConfigJson(t.config),
                                  resume ? &resume->checkpointText : nullptr);
    const QString problem =
        rig_->startTrial(std::move(supervisor), *calibration, observer(session_->recording()));
    if (!problem.isEmpty()) {
        emit errorOccurred(RunCause::Setup, tr("Cannot start: %1").arg(problem));
        return;
    }
    trialActive_ = true;
    setState(EngineState::Running);
    if (resume) {
        emit sessionResumed(setup_->trial, run, decisions);
        for (const LegRecord& leg : resume->keptLegs)
            if (leg.run == run) emit legEnded(leg); // the learning curves start where the run was
    }
    emit runStarted(run, session_->directory());
}

} // namespace coopdyna
