#include "SimulatedRigWorker.h"

#include "RigSnapshot.h"
#include "SessionRecorder.h"
#include "SessionResume.h"
#include "StationCameraPoseSource.h"
#include "files/ExperimentCheckpointFile.h"
#include "rig/SimulatedRig.h"

#include <QDir>
#include <QLoggingCategory>
#include <QTimer>
#include <algorithm>

Q_LOGGING_CATEGORY(lcRigGui, "coopdyna.gui.rig")

namespace coopdyna {

namespace {
constexpr const char* kSimCameraGone = "the simulated camera delivers no frames";
} // namespace

// RigWorker: the simulated rig.

RigWorker::RigWorker(RigEngineSettings settings, std::shared_ptr<std::atomic<bool>> framePending)
    : settings_(std::move(settings)), framePending_(std::move(framePending)) {}

RigWorker::~RigWorker() = default;

void RigWorker::reportOnce(const QString& cause, const QString& message) {
    if (reported_.contains(cause)) return;
    reported_ << cause;
    qCWarning(lcRigGui).noquote() << cause << message;
    emit errorOccurred(cause, message);
}

void RigWorker::record(const QString& event) {
    if (!recorder_) return;
    const QString e = recorder_->recordEvent(event);
    if (!e.isEmpty())
        reportOnce(QStringLiteral("recording"),
                   tr("Recording failed (the run goes on): %1").arg(e));
}

void RigWorker::setState(EngineState state) {
    if (state == state_) return;
    state_ = state;
    qCInfo(lcRigGui) << "state" << engineStateName(state);
    emit stateChanged(state);
}

// A fresh supervisor, simulated robots at their homes and the camera; throws nothing. Resumed: the
// supervisor of run `resume->run` restored from its checkpoint, each robot at the centre of the
// cell the checkpoint has it in (a checkpoint is written only when every robot has arrived).
bool RigWorker::buildRig(bool forRun, const SessionResume* resume) {
    if (!setup_) return false;
    const TrialSetup& t = setup_->trial;
    try {
        auto supervisor =
            std::make_unique<rig::RigTrialSupervisor>(t.maze, t.config, settings_.robots.controller,
                                                      resume   ? resume->run
                                                      : forRun ? run_ + 1
                                                               : std::max(run_, 1));
        std::vector<Cell> starts = supervisor->homes();
        if (resume) {
            supervisor->restore(resume->checkpointText, resume->checkpointSource, false);
            for (std::size_t r = 0; r < starts.size(); ++r)
                starts[r] = supervisor->robots()[r].agent.position();
        }
        rig::SimulatedRigSettings s;
        s.physics = settings_.robots.physics;
        s.baud = settings_.baud;
        s.seed = t.config.seed;
        s.trackingRate = settings_.trackingRate;
        auto rig = std::make_unique<rig::SimulatedRig>(t.maze, starts, s);
        const CameraGroundMap h =
            setup_->calibration ? *setup_->calibration : stationCameraHomography(t.maze);
        auto camera = std::make_unique<StationCameraPoseSource>(
            rig->arena(), settings_.markers, stationCameraOptions(t.maze, t.config.seed), h);
        camera->setCameraGone(cameraGone_);
        camera_ = camera.get();
        rig->setPoseSource(std::move(camera));
        rig->setLinkCut(linkCut_);
        for (const auto& [robot, keep] : dropouts_)
            camera_->setTrackingDropout(robot, keep);
        windowFrames_ = 0; // the new camera counts from zero
        if (window_.isValid()) window_.start();
        windowTracked0_.assign(static_cast<std::size_t>(t.config.robots), 0);
        posesPerSecond_.assign(static_cast<std::size_t>(t.config.robots), 0.0);
        supervisor->onLegEnded = [this](const LegRecord& leg) {
            if (recorder_) {
                const QString e = recorder_->recordLeg(leg);
                if (!e.isEmpty())
                    reportOnce(QStringLiteral("recording"),
                               tr("Recording failed (the run goes on): %1").arg(e));
            }
            checkpointDue_ = true;
            emit legEnded(leg);
        };
        supervisor->onPauseChanged = [this](rig::PauseCause cause) { onPauseCause(cause); };
        loop_.reset();
        rig_ = std::move(rig);
        supervisor_ = std::move(supervisor);
        loop_ = std::make_unique<rig::SimulatedRigLoop>(*rig_, *supervisor_);
        lastSeen_.assign(static_cast<std::size_t>(t.config.robots), std::nullopt);
        // The robots stand at their homes: show them there until the tracker says otherwise.
        for (int r = 0; r < rig_->arena().robotCount(); ++r)
            lastSeen_[static_cast<std::size_t>(r)] = rig_->arena().robot(r).pose();
        lastFrameIndex_ = -1;
        return true;
    } catch (const std::exception& e) {
        emit errorOccurred(QStringLiteral("setup"),
                           tr("Cannot run on the rig: %1").arg(QString::fromUtf8(e.what())));
        supervisor_.reset();
        loop_.reset();
        rig_.reset();
        camera_ = nullptr;
        return false;
    }
}

void RigWorker::checkpoint(bool force) {
    if (!recorder_ || !supervisor_ || !setup_ || !supervisor_->betweenSteps()) return;
    if (!force && checkpointClock_.isValid() &&
        checkpointClock_.elapsed() < kRigCheckpointIntervalMs)
        return;
    checkpointClock_.start();
    checkpointDue_ = false;
    const QString e = recorder_->writeCheckpoint(run_, setup_->trial.config, supervisor_->team(),
                                                 SessionKind::Rig);
    if (!e.isEmpty())
        reportOnce(QStringLiteral("recording"),
                   tr("Recording failed (the run goes on): %1").arg(e));
}

void RigWorker::resumeSession(const QString& directory) {
    if (state_ == EngineState::Running || state_ == EngineState::Paused) {
        emit errorOccurred(QStringLiteral("resume"),
                           tr("Cannot resume %1: a run is going; stop it first").arg(directory));
        return;
    }
    // Everything is read and checked first; only then is legs.csv cut and the recording continued.
    QString error;
    std::optional<SessionResume> resume = loadSessionResume(directory, error, SessionKind::Rig);
    if (!resume) {
        qCWarning(lcRigGui).noquote() << "resume:" << error;
        emit errorOccurred(QStringLiteral("resume"), tr("Cannot resume: %1").arg(error));
        return;
    }
    const std::optional<RigSetup> previous = setup_;
    // The simulated camera frames the session's maze itself (an operator's calibration was of
    // another).
    setup_ = RigSetup{TrialSetup{resume->maze, resume->config, directory}, std::nullopt, {}};
    if (!buildRig(true, &*resume)) {
        setup_ = previous;
        return;
    }
    try {
        cutLegsCsv(QDir(directory).filePath(QStringLiteral("legs.csv")), resume->legsBytes);
    } catch (const std::exception& e) {
        emit errorOccurred(QStringLiteral("resume"),
                           tr("Cannot resume: %1").arg(QString::fromStdString(e.what())));
        return;
    }
    run_ = resume->run;
    ensureTimer();
    recorder_ = std::make_unique<SessionRecorder>(directory);
    recorderDirectory_ = directory;
    checkpointDue_ = false;
    checkpointClock_.start();
    reported_.clear();
    record(tr("run %1 resumed on the simulated rig from its checkpoint at decision %2 (legs.csv "
              "keeps %3 rows)")
               .arg(run_)
               .arg(supervisor_->ticks())
               .arg(resume->csvRows));
    emit sessionResumed(setup_->trial, run_, supervisor_->ticks());
    for (const LegRecord& leg : resume->keptLegs)
        if (leg.run == run_) emit legEnded(leg); // the learning curves start where the run was
    emit runStarted(run_, directory);
    if (supervisor_->finished()) {
        record(tr("run %1 had finished: nothing to continue").arg(run_));
        setState(EngineState::Finished);
        publish(true);
        return;
    }
    lastTickMs_ = wall_.elapsed();
    setState(EngineState::Running);
    publish(true);
}

// Recorded here; shown by the window from the snapshots' typed faults (every one that holds).
void RigWorker::onPauseCause(rig::PauseCause cause) {
    record(cause == rig::PauseCause::None ? tr("rig resumed")
                                          : tr("rig paused: %1").arg(rig::pauseCauseName(cause)));
}

void RigWorker::prepare(const RigSetup& setup) {
    if (state_ == EngineState::Running || state_ == EngineState::Paused) return;
    // After a run the robots stay where they stopped until the arena or the team changes.
    const bool same = setup_ && rig_ && setup_->trial.maze == setup.trial.maze &&
                      setup_->trial.config.robots == setup.trial.config.robots;
    setup_ = setup;
    if (same && state_ != EngineState::Idle) return;
    if (!buildRig(false)) return;
    ensureTimer();
    lastPreviewMs_ = -1000;
    publish(true);
}

void RigWorker::ensureTimer() {
    if (timer_) return;
    wall_.start();
    window_.start();
    timer_ = std::make_unique<QTimer>();
    timer_->setTimerType(Qt::PreciseTimer);
    timer_->setInterval(10);
    connect(timer_.get(), &QTimer::timeout, this, &RigWorker::tick);
    timer_->start();
}

void RigWorker::start() {
    if (state_ == EngineState::Running) return;
    if (state_ == EngineState::Paused) {
        record(tr("resumed"));
        lastTickMs_ = wall_.elapsed();
        setState(EngineState::Running);
        return;
    }
    if (!setup_) {
        emit errorOccurred(QStringLiteral("setup"),
                           tr("Nothing to run: no maze and parameters were given"));
        return;
    }
    if (const QString problem = checkTrialSetup(setup_->trial.maze, setup_->trial.config);
        !problem.isEmpty()) {
        emit errorOccurred(QStringLiteral("setup"), tr("Cannot start: %1").arg(problem));
        return;
    }
    if (!buildRig(true)) return;
    ensureTimer();
    ++run_;
    const TrialSetup& t = setup_->trial;
    if (t.recordDirectory.isEmpty()) {
        recorder_.reset();
    } else if (!recorder_ || recorderDirectory_ != t.recordDirectory) {
        recorder_ = std::make_unique<SessionRecorder>(t.recordDirectory);
        recorderDirectory_ = t.recordDirectory;
    }
    reported_.clear();
    if (recorder_) {
        QString e = recorder_->beginRun(run_, t.maze, t.config);
        if (e.isEmpty())
            e = writeCalibration(recorder_->directory(), run_, setup_->calibrationJson);
        if (!e.isEmpty())
            reportOnce(QStringLiteral("recording"),
                       tr("Recording failed (the run goes on): %1").arg(e));
        record(tr("rig: simulated, time scale %1").arg(settings_.timeScale));
    }
    checkpoint(true);
    lastTickMs_ = wall_.elapsed();
    setState(EngineState::Running);
    emit runStarted(run_, recorder_ ? recorder_->directory() : QString());
    publish(true);
}

void RigWorker::pause() {
    if (state_ != EngineState::Running) return;
    // The simulated world waits with the trial; the robots get stop first when it resumes.
    if (rig_) rig_->stopAll();
    checkpoint(true); // only between steps: mid-drive the previous checkpoint stands
    record(tr("paused at decision %1").arg(supervisor_ ? supervisor_->ticks() : 0));
    setState(EngineState::Paused);
    publish(true);
}

void RigWorker::stop() {
    if (state_ != EngineState::Running && state_ != EngineState::Paused) return;
    if (rig_) rig_->stopAll();
    checkpoint(true);
    record(tr("stopped at decision %1").arg(supervisor_ ? supervisor_->ticks() : 0));
    setState(EngineState::Stopped);
    publish(true);
}

void RigWorker::emergencyStop() {
    // The robots stop and coast to rest in the simulation, which goes on so that the camera shows
    // it.
    if (supervisor_) supervisor_->setEmergencyStop(true);
    if (rig_) rig_->stopAll();
    qCWarning(lcRigGui) << "E-STOP";
    record(tr("E-STOP at decision %1").arg(supervisor_ ? supervisor_->ticks() : 0));
    const bool wasActive = state_ == EngineState::Running || state_ == EngineState::Paused;
    setState(EngineState::EmergencyStopped);
    if (wasActive) {
        lastTickMs_ = wall_.elapsed();
        checkpoint(true); // after the stop is announced
    }
    publish(true);
}

void RigWorker::setTimeScale(double timeScale) {
    settings_.timeScale = std::clamp(timeScale, 0.01, 100.0);
}

void RigWorker::setCalibration(const CameraGroundMap& h) {
    if (setup_) setup_->calibration = h;
    if (camera_) camera_->setCalibration(h);
}

void RigWorker::setCameraGone(bool gone) {
    cameraGone_ = gone;
    if (camera_) camera_->setCameraGone(gone);
    if (gone)
        reportOnce(runCauseKey(RunCause::CameraGone),
                   runCauseMessage({RunCause::CameraGone, kSimCameraGone}));
    else {
        reported_.removeAll(QStringLiteral("camera"));
        emit causeCleared(QStringLiteral("camera"));
    }
}

void RigWorker::setLinkCut(bool cut) {
    linkCut_ = cut;
    if (rig_) rig_->setLinkCut(cut);
}

void RigWorker::setTrackingDropout(int robot, int keepOneIn) {
    std::erase_if(dropouts_, [robot](const auto& d) { return d.first == robot; });
    dropouts_.emplace_back(robot, keepOneIn);
    if (camera_) camera_->setTrackingDropout(robot, keepOneIn);
}

void RigWorker::shutdown() {
    if (state_ == EngineState::Running || state_ == EngineState::Paused) stop();
    timer_.reset();
    if (rig_) rig_->stopAll();
}

// Rig time follows the wall clock times the scale, at most 50 ms of wall time per tick, so a slow
// machine falls behind instead of freezing the thread. Stopped or E-stopped, the world still moves
// (robots coast to rest), the decisions do not.
void RigWorker::tick() {
    if (!rig_ || !supervisor_ || !loop_) return;
    const qint64 nowMs = wall_.elapsed();
    const double wallDelta = std::clamp((nowMs - lastTickMs_) / 1000.0, 0.0, 0.05);
    lastTickMs_ = nowMs;
    if (state_ == EngineState::Running) {
        // The first physics step at which every robot has arrived after a leg ended: the team's
        // checkpoint is the arena's state then (docs/rig.md, "Resuming a rig session").
        const bool done = loop_->runUntil(rig_->time() + wallDelta * settings_.timeScale,
                                          [this](const rig::SimulatedRig&) {
                                              if (checkpointDue_ && supervisor_->betweenSteps())
                                                  checkpoint(false);
                                          });
        if (done) {
            rig_->stopAll();
            checkpoint(true);
            record(tr("run %1 finished after %2 decisions").arg(run_).arg(supervisor_->ticks()));
            setState(EngineState::Finished);
            publish(true);
            return;
        }
    } else if (state_ == EngineState::EmergencyStopped || state_ == EngineState::Stopped ||
               state_ == EngineState::Finished) {
        // Let the robots come to rest on stop commands; no decisions.
        const double until = rig_->time() + wallDelta * settings_.timeScale;
        while (rig_->time() < until)
            rig_->step();
        if (nowMs - lastPreviewMs_ >= kPreviewIntervalMs) {
            lastPreviewMs_ = nowMs;
            camera_->poses(rig_->time());
        }
    } else if (state_ == EngineState::Idle && nowMs - lastPreviewMs_ >= kPreviewIntervalMs) {
        lastPreviewMs_ = nowMs;
        camera_->poses(rig_->time());
    }
    if (nowMs - lastPublishMs_ >= kPublishIntervalMs) publish(false);
    // The snapshot and the checkpoint stopped `--planning auto`'s thread: it plans on till the
    // next cycle.
    if (state_ == EngineState::Running) supervisor_->resumePlanning();
}

void RigWorker::publish(bool force) {
    if (!rig_ || !supervisor_ || !camera_) return;
    const qint64 nowMs = wall_.elapsed();
    lastPublishMs_ = nowMs;
    const auto& seen = camera_->lastPoses();
    for (std::size_t i = 0; i < seen.size() && i < lastSeen_.size(); ++i)
        if (seen[i]) lastSeen_[i] = seen[i];
    // Rates over windows of at least half a second.
    const qint64 windowMs = window_.elapsed();
    if (windowMs >= 500) {
        const double s = windowMs / 1000.0;
        cameraFps_ = (camera_->frameCount() - windowFrames_) / s;
        decisionsPerSecond_ = (supervisor_->ticks() - windowTicks0_) / s;
        // A control cycle per tracked frame; none reach the robots while the link is cut.
        controlRate_ = state_ == EngineState::Running && !linkCut_ ? cameraFps_ : 0.0;
        const std::vector<long>& tracked = camera_->trackedFrames();
        windowTracked0_.resize(tracked.size(), 0);
        posesPerSecond_.resize(tracked.size(), 0.0);
        for (std::size_t i = 0; i < tracked.size(); ++i) {
            posesPerSecond_[i] = cameraGone_ ? 0.0 : (tracked[i] - windowTracked0_[i]) / s;
            windowTracked0_[i] = tracked[i];
        }
        windowFrames_ = camera_->frameCount();
        windowTicks0_ = supervisor_->ticks();
        window_.start();
    }
    // Outside a running trial every robot has been sent stop (stopAll), whatever the loop decided
    // last.
    const std::vector<DriveCommand> commands =
        state_ == EngineState::Running
            ? loop_->lastCommands()
            : std::vector<DriveCommand>(supervisor_->robots().size(), DriveCommand::stop());
    auto snap =
        rigSnapshot(*setup_, *supervisor_, state_, run_, lastSeen_, seen, commands, rig_->linkUp());
    snap->cameraFps = cameraGone_ ? 0.0 : cameraFps_;
    snap->trackingMsPerFrame = camera_->lastTrackingMs();
    snap->controlRate = controlRate_;
    snap->timeScale = settings_.timeScale;
    snap->rigCameraFps = snap->cameraFps / settings_.timeScale;
    snap->rigControlRate = controlRate_ / settings_.timeScale;
    if (state_ != EngineState::Running) snap->faults.clear(); // a stopped trial waits for nothing
    if (cameraGone_) markCameraGone(*snap, kSimCameraGone);
    snap->ticksPerSecond = state_ == EngineState::Running ? decisionsPerSecond_ : 0.0;
    int active = 0;
    for (const RobotRun& r : supervisor_->robots())
        active += r.finished ? 0 : 1;
    snap->planningStepsPerSecond =
        snap->ticksPerSecond * active * setup_->trial.config.params.planningSteps;
    for (std::size_t i = 0; i < snap->robots.size(); ++i) {
        snap->robots[i].stepsPerSecond = controlRate_;
        snap->robots[i].posesPerSecond = i < posesPerSecond_.size() ? posesPerSecond_[i] : 0.0;
    }
    emit snapshotReady(std::move(snap));
    // The newest frame only, and only when the UI has taken the previous one.
    const long index = camera_->frameCount();
    if (!cameraGone_ && index != lastFrameIndex_ && (force || !framePending_->load()) &&
        !camera_->lastFrame().empty()) {
        lastFrameIndex_ = index;
        framePending_->store(true);
        emit frameReady(toImage(camera_->lastFrame()));
    }
}

} // namespace coopdyna
