#include "HardwareRigSession.h"

#include "RecorderThread.h"
#include "RigSnapshot.h"
#include "SessionRecorder.h"
#include "SessionResume.h"
#include "experiment/Checkpoint.h"
#include "files/ExperimentCheckpointFile.h"
#include "radio/RadioLink.h"

#include <QDir>

namespace coopdyna {

HardwareRigSession::HardwareRigSession(RigEngineSettings settings, QObject* parent)
    : QObject(parent), settings_(std::move(settings)) {
    rig::HardwareRigSettings h;
    h.camera = settings_.camera;
    h.serial = settings_.serial;
    h.baud = settings_.baud;
    h.markers = settings_.markers;
    h.staleAfter = 0.5; // a pose older than half a second is lost: the trial pauses
    hardware_ = std::make_unique<rig::HardwareRig>(h);
    rig::HardwareRig* rig = hardware_.get();
    connect(rig, &rig::HardwareRig::displayFrame, this, &HardwareRigSession::onFrame);
    connect(rig, &rig::HardwareRig::posesPerSecond, this,
            [this](const QList<double>& rates) { posesPerSecond_ = rates; });
    connect(rig, &rig::HardwareRig::cameraFps, this, [this](double fps) { cameraFps_ = fps; });
    // One notice per outage: the capture reports a lost stream once per connection and retries
    // with backoff; while it is down, the supervisor's "tracking lost" pause is the same cause.
    connect(rig, &rig::HardwareRig::cameraError, this, [this](const QString& message) {
        cameraDown_ = true;
        cameraMessage_ = message;
        framesAgain_.invalidate();
        record(tr("camera: %1").arg(message));
        reportOnce(runCauseKey(RunCause::CameraGone),
                   trialActive_ ? runCauseMessage({RunCause::CameraGone, message.toStdString()})
                                : tr("Camera gone: %1").arg(message));
    });
    connect(rig, &rig::HardwareRig::cameraEnded, this, [this] {
        cameraDown_ = true;
        cameraMessage_ = tr("the stream %1 ended").arg(settings_.camera);
        framesAgain_.invalidate();
        reportOnce(runCauseKey(RunCause::CameraGone), tr("Camera gone: %1").arg(cameraMessage_));
    });
    // The port's own words ("cannot open /dev/ttyUSB0: No such file or directory", "the port went
    // away") are the detail of the link-lost line, not a line of their own: one cause, one line.
    connect(rig, &rig::HardwareRig::radioError, this, [this](const QString& message) {
        radioMessage_ = message.startsWith(QLatin1String("radio: ")) ? message.mid(7) : message;
        record(tr("radio: %1").arg(radioMessage_));
    });
    connect(rig, &rig::HardwareRig::radioConnected, this, [this] { radioMessage_.clear(); });
    connect(rig, &rig::HardwareRig::legEnded, this, [this](const LegRecord& leg) {
        if (recorder_) recorder_->post([leg](SessionRecorder& r) { return r.recordLeg(leg); });
        checkpointDue_->store(true);
        emit legEnded(leg);
    });
    connect(rig, &rig::HardwareRig::pauseChanged, this, &HardwareRigSession::onPause);
    connect(rig, &rig::HardwareRig::finished, this, [this] {
        record(tr("run %1 finished").arg(run_));
        setState(EngineState::Finished);
    });
}

HardwareRigSession::~HardwareRigSession() {
    hardware_.reset(); // the robots get stop; every rig thread ends
    recorder_.reset();
}

void HardwareRigSession::setState(EngineState state) {
    if (state == state_) return;
    state_ = state;
    emit stateChanged(state);
}

void HardwareRigSession::reportOnce(const QString& cause, const QString& message) {
    if (reported_.contains(cause)) return;
    reported_ << cause;
    emit errorOccurred(cause, message);
}

void HardwareRigSession::record(const QString& event) {
    if (recorder_) recorder_->post([event](SessionRecorder& r) { return r.recordEvent(event); });
}

void HardwareRigSession::flushRecording() {
    if (recorder_) recorder_->flush();
}

// A copy of the newest frame, for display only (the tracker has it already on its own thread).
void HardwareRigSession::onFrame(const VideoFrame& frame, double trackingMs) {
    hardware_->displayFrameTaken();
    trackingMs_ = trackingMs;
    lastFrameClock_.start();
    // Frames flow again (the capture reconnected): the cause is resolved. One frame is not
    // enough: it may have been in flight when the stream stopped.
    if (cameraDown_ && !framesAgain_.isValid()) framesAgain_.start();
    if (cameraDown_ && framesAgain_.elapsed() >= 200) {
        cameraDown_ = false;
        reported_.removeAll(QStringLiteral("camera"));
        record(tr("camera: frames again"));
        emit causeCleared(QStringLiteral("camera"));
    }
    emit frameReady(toImage(frame.image));
}

// Recorded here; the window lists every fault from the snapshots. The camera is inferred: a
// "tracking lost" while no frame has reached the UI for as long as the poses have been stale is
// the camera's, whichever of this pause and the capture's own report comes first.
void HardwareRigSession::onPause(rig::PauseCause cause) {
    record(cause == rig::PauseCause::None ? tr("rig resumed")
                                          : tr("rig paused: %1").arg(rig::pauseCauseName(cause)));
    if (cause == rig::PauseCause::TrackingLost &&
        (cameraDown_ || !lastFrameClock_.isValid() || lastFrameClock_.elapsed() > 400)) {
        if (!cameraDown_) cameraMessage_ = tr("no frames from %1").arg(settings_.camera);
        cameraDown_ = true;
        framesAgain_.invalidate();
        reportOnce(runCauseKey(RunCause::CameraGone),
                   runCauseMessage({RunCause::CameraGone, cameraMessage_.toStdString()}));
    }
}

void HardwareRigSession::publish(const std::shared_ptr<TeamSnapshot>& snap, long trial) {
    if (trial != trial_ || !trialActive_) return; // an earlier trial's, queued before its stop
    // The camera's rates are known on this (the UI) thread.
    snap->cameraFps = cameraDown_ ? 0.0 : cameraFps_;
    if (cameraDown_) markCameraGone(*snap, cameraMessage_.toStdString());
    for (RunCauseNotice& f : snap->faults)
        if (f.cause == RunCause::LinkLost) f.detail = radioMessage_.toStdString();
    snap->trackingMsPerFrame = trackingMs_;
    // No frame for a second: the tracker has nothing to count, so no robot has fresh poses.
    const bool frames = lastFrameClock_.isValid() && lastFrameClock_.elapsed() < 1000;
    for (std::size_t i = 0; i < snap->robots.size(); ++i)
        snap->robots[i].posesPerSecond =
            frames && static_cast<qsizetype>(i) < posesPerSecond_.size()
                ? posesPerSecond_[static_cast<qsizetype>(i)]
                : 0.0;
    emit snapshotReady(TeamSnapshotPtr(snap));
}

void HardwareRigSession::start() {
    startTrial(nullptr);
}

void HardwareRigSession::pause() {
    if (state_ == EngineState::Running) stop();
}

void HardwareRigSession::stop() {
    if (state_ != EngineState::Running) return;
    stopTrial();
    setState(EngineState::Stopped);
}

void HardwareRigSession::emergencyStop() {
    // Straight to the radio thread (stop frames to all robots) and to the supervisor.
    hardware_->setEmergencyStop(true);
    record(tr("E-STOP"));
    setState(EngineState::EmergencyStopped);
}

void HardwareRigSession::setCalibration(const CameraGroundMap& h) {
    if (setup_) setup_->calibration = h;
    hardware_->setCalibration(h);
}

void HardwareRigSession::resumeSession(const QString& directory) {
    if (state_ == EngineState::Running) {
        emit errorOccurred(QStringLiteral("resume"),
                           tr("Cannot resume %1: a run is going; stop it first").arg(directory));
        return;
    }
    // A checkpoint is a few kilobytes to a few megabytes: read here, once, before anything moves.
    QString error;
    std::optional<SessionResume> resume = loadSessionResume(directory, error, SessionKind::Rig);
    if (!resume) {
        emit errorOccurred(QStringLiteral("resume"), tr("Cannot resume: %1").arg(error));
        return;
    }
    const std::optional<CameraGroundMap> calibration = setup_ ? setup_->calibration : std::nullopt;
    const QByteArray calibrationJson = setup_ ? setup_->calibrationJson : QByteArray();
    setup_ =
        RigSetup{TrialSetup{resume->maze, resume->config, directory}, calibration, calibrationJson};
    startTrial(&*resume);
}

// Ends the trial without waiting: the rig's teardown thread stops the robots and closes the port.
// What the engine thread still queues for it is dropped (publish, checkpoints: trial_ moves on).
void HardwareRigSession::stopTrial() {
    trialActive_ = false;
    ++trial_;
    hardware_->stopTrial();
}

// The supervisor on the rig's engine thread (rig::HardwareRig, as `run --rig hardware`); its cycle
// observer publishes snapshots at most 30 times a second and checkpoints between steps.
void HardwareRigSession::startTrial(const SessionResume* resume) {
    if (state_ == EngineState::Running) return;
    if (!setup_) {
        emit errorOccurred(QStringLiteral("setup"),
                           tr("Nothing to run: no maze and parameters were given"));
        return;
    }
    const TrialSetup& t = setup_->trial;
    if (const QString problem = checkTrialSetup(t.maze, t.config); !problem.isEmpty()) {
        emit errorOccurred(QStringLiteral("setup"), tr("Cannot start: %1").arg(problem));
        return;
    }
    if (!setup_->calibration) {
        emit errorOccurred(QStringLiteral("setup"),
                           tr("Cannot start on the hardware rig: no calibration (give "
                              "--calibration FILE or calibrate)"));
        return;
    }
    if (static_cast<int>(settings_.markers.robots.size()) < t.config.robots) {
        emit errorOccurred(QStringLiteral("setup"),
                           tr("Cannot start: the markers describe only %1 robots")
                               .arg(settings_.markers.robots.size()));
        return;
    }
    stopTrial();
    std::unique_ptr<rig::RigTrialSupervisor> supervisor;
    try {
        supervisor = std::make_unique<rig::RigTrialSupervisor>(
            t.maze, t.config, settings_.robots.controller, resume ? resume->run : run_ + 1);
        // Resumed: no robot drives until every one stands in its checkpoint cell (docs/rig.md).
        if (resume) supervisor->restore(resume->checkpointText, resume->checkpointSource, true);
    } catch (const std::exception& e) {
        emit errorOccurred(resume ? QStringLiteral("resume") : QStringLiteral("setup"),
                           tr("Cannot run on the rig: %1").arg(QString::fromUtf8(e.what())));
        return;
    }
    if (resume) {
        try {
            cutLegsCsv(QDir(resume->directory).filePath(QStringLiteral("legs.csv")),
                       resume->legsBytes);
        } catch (const std::exception& e) {
            emit errorOccurred(QStringLiteral("resume"),
                               tr("Cannot resume: %1").arg(QString::fromStdString(e.what())));
            return;
        }
        run_ = resume->run;
        recorder_.reset(); // reopened below on the cut legs.csv
    } else {
        ++run_;
    }
    reported_.clear();
    radioMessage_.clear();

    // The recorder writes on its own thread, in the order of the posts: the legs, events and
    // checkpoints of this run, none on the UI thread.
    if (t.recordDirectory.isEmpty()) {
        recorder_.reset();
    } else if (!recorder_ || recorder_->directory() != t.recordDirectory) {
        recorder_ = std::make_unique<RecorderThread>(t.recordDirectory);
        connect(recorder_.get(), &RecorderThread::failed, this, [this](const QString& e) {
            reportOnce(QStringLiteral("recording"),
                       tr("Recording failed (the run goes on): %1").arg(e));
        });
    }
    if (recorder_ && resume) {
        record(tr("run %1 resumed on the hardware rig from its checkpoint at decision %2 (legs.csv "
                  "keeps %3 rows); waiting until every robot is in its checkpoint cell")
                   .arg(run_)
                   .arg(supervisor->ticks())
                   .arg(resume->csvRows));
    } else if (recorder_) {
        recorder_->post(
            [run = run_, maze = t.maze, config = t.config, calibration = setup_->calibrationJson,
             event =
                 tr("rig: hardware, camera %1, radio %2").arg(settings_.camera, settings_.serial)](
                SessionRecorder& r) {
                QString e = r.beginRun(run, maze, config);
                if (e.isEmpty()) e = writeCalibration(r.directory(), run, calibration);
                if (e.isEmpty()) e = r.recordEvent(event);
                return e;
            });
    }
    // The start of the run is a consistency point (no drive yet); then, after legs end, the first
    // control cycle with no drive active, at most once a second (the cycle is on the engine thread;
    // its text comes to this thread queued behind the legs it counts, and is posted to the
    // recorder after them).
    checkpointDue_->store(false);
    if (recorder_ && !resume)
        recorder_->post([run = run_, config = t.config,
                         text = std::make_shared<const std::string>(
                             writeCheckpoint(supervisor->team()))](SessionRecorder& r) {
            return r.writeCheckpoint(run, config, *text, SessionKind::Rig);
        });

    // Snapshots from the engine thread: the cycle observer copies at most 30 times a second.
    struct Gate {
        QElapsedTimer clock;
        qint64 last = -1000;
        std::vector<std::optional<GroundPose>> lastSeen;
        qint64 windowStart = 0;
        long cycles = 0, ticks0 = 0;
        double rate = 0, decisions = 0;
        qint64 lastCheckpoint = -kRigCheckpointIntervalMs;
        bool wasStopped = false;
        std::atomic<radio::RadioLink*> link{nullptr}; // set once the trial has started
    };
    auto gate = std::make_shared<Gate>();
    gate->clock.start();
    const bool recording = recorder_ != nullptr;
    const std::shared_ptr<std::atomic<bool>> due = checkpointDue_;
    const RigSetup setup = *setup_;
    const int run = run_;
    const long trial = trial_;
    rig::RigTrialRunnerSettings runnerSettings;
    runnerSettings.onCycle = [this, gate, setup, run, trial, recording,
                              due](const rig::RigTrialSupervisor& s,
                                   const std::vector<std::optional<GroundPose>>& seen,
                                   const std::vector<DriveCommand>& commands) {
        // The link outlives every cycle (the teardown ends the runner first).
        const radio::RadioLink* link = gate->link.load();
        const bool linkUp = link && link->isConnected();
        // The control rate counts the cycles whose commands can reach the robots: none while the
        // link is down.
        if (linkUp) ++gate->cycles;
        // An E-STOP (or a finished run) between steps is a consistency point too.
        const bool stopped = s.emergencyStop() || s.finished();
        const bool stopping = stopped && !gate->wasStopped;
        gate->wasStopped = stopped;
        if (recording && s.betweenSteps() && !s.awaitingPlacement() &&
            (stopping || (due->load() && gate->clock.elapsed() - gate->lastCheckpoint >=
                                             kRigCheckpointIntervalMs))) {
            gate->lastCheckpoint = gate->clock.elapsed();
            due->store(false);
            QMetaObject::invokeMethod(
                this,
                [this, run, trial, config = setup.trial.config,
                 text = std::make_shared<const std::string>(writeCheckpoint(s.team()))] {
                    if (!recorder_ || trial != trial_ || run != run_) return;
                    recorder_->post([run, config, text](SessionRecorder& r) {
                        return r.writeCheckpoint(run, config, *text, SessionKind::Rig);
                    });
                },
                Qt::QueuedConnection);
        }
        gate->lastSeen.resize(seen.size());
        for (std::size_t i = 0; i < seen.size(); ++i)
            if (seen[i]) gate->lastSeen[i] = seen[i];
        const qint64 now = gate->clock.elapsed();
        if (now - gate->windowStart >= 500) {
            const double sec = (now - gate->windowStart) / 1000.0;
            gate->rate = gate->cycles / sec;
            gate->decisions = (s.ticks() - gate->ticks0) / sec;
            gate->cycles = 0;
            gate->ticks0 = s.ticks();
            gate->windowStart = now;
        }
        if (now - gate->last < kPublishIntervalMs && !s.finished()) return;
        gate->last = now;
        auto snap = rigSnapshot(
            setup, s, s.emergencyStop() ? EngineState::EmergencyStopped : EngineState::Running, run,
            gate->lastSeen, seen, commands, linkUp);
        snap->controlRate = gate->rate;
        snap->ticksPerSecond = gate->decisions;
        snap->planningStepsPerSecond = gate->decisions * static_cast<double>(s.robots().size()) *
                                       setup.trial.config.params.planningSteps;
        for (RobotSnapshot& r : snap->robots)
            r.stepsPerSecond = gate->rate;
        QMetaObject::invokeMethod(
            this, [this, snap, trial] { publish(snap, trial); }, Qt::QueuedConnection);
    };
    const QString problem =
        hardware_->startTrial(std::move(supervisor), *setup_->calibration, runnerSettings);
    if (!problem.isEmpty()) {
        emit errorOccurred(QStringLiteral("setup"), tr("Cannot start: %1").arg(problem));
        return;
    }
    gate->link.store(hardware_->link());
    trialActive_ = true;
    setState(EngineState::Running);
    if (resume) {
        emit sessionResumed(setup_->trial, run_, resume->executor ? resume->executor->ticks() : 0);
        for (const LegRecord& leg : resume->keptLegs)
            if (leg.run == run_) emit legEnded(leg);
    }
    emit runStarted(run_, recorder_ ? recorder_->directory() : QString());
}

} // namespace coopdyna
