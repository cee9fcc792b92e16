#include "RigEngine.h"

#include "RecorderThread.h"
#include "SessionRecorder.h"
#include "SessionResume.h"
#include "StationCameraPoseSource.h"
#include "experiment/Checkpoint.h"
#include "files/ExperimentCheckpointFile.h"
#include "radio/RadioLink.h"
#include "rig/LatestPoses.h"
#include "rig/RigTrialRunner.h"
#include "rig/SimulatedRig.h"
#include "vision/MarkerTracker.h"
#include "vision/VideoCaptureSource.h"

#include <QDir>
#include <QLoggingCategory>
#include <QSaveFile>
#include <QTimer>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

Q_LOGGING_CATEGORY(lcRigGui, "coopdyna.gui.rig")

namespace coopdyna {

namespace {

constexpr qint64 kPublishIntervalMs = 33; // at most 30 snapshots and frames per second
constexpr qint64 kPreviewIntervalMs = 66; // the idle camera preview
// A rig checkpoint after legs end, at most once a second (as the grid session's, EngineWorker).
constexpr qint64 kRigCheckpointIntervalMs = 1000;
constexpr const char* kSimCameraGone = "the simulated camera delivers no frames";

QImage toImage(const cv::Mat& bgr) {
    if (bgr.empty() || bgr.type() != CV_8UC3) return {};
    return QImage(bgr.data, bgr.cols, bgr.rows, static_cast<qsizetype>(bgr.step),
                  QImage::Format_BGR888)
        .copy();
}

std::string commandText(const DriveCommand& c) {
    if (!c.drive && std::abs(c.differential) < 1e-9) return "stop";
    char text[48];
    if (c.drive)
        std::snprintf(text, sizeof text, "drive, turn %+.2f", c.differential);
    else
        std::snprintf(text, sizeof text, "turn %+.2f", c.differential);
    return text;
}

// The supervisor's causes that hold, as the window's typed faults (the E-STOP is a state, not a
// fault): tracking names the lost robots, placement names each robot and the cell it belongs in.
std::vector<RunCauseNotice> rigFaults(const rig::RigTrialSupervisor& s) {
    std::vector<RunCauseNotice> faults;
    for (const rig::PauseCause c : s.causes()) {
        switch (c) {
        case rig::PauseCause::LinkLost:
            faults.push_back({RunCause::LinkLost, {}});
            break;
        case rig::PauseCause::TrackingLost: {
            std::string who = s.lostRobots().size() == 1 ? "robot " : "robots ";
            for (std::size_t i = 0; i < s.lostRobots().size(); ++i)
                who += (i ? ", " : "") + std::to_string(s.lostRobots()[i] + 1);
            faults.push_back({RunCause::TrackingLost, s.lostRobots().empty() ? "" : who});
            break;
        }
        case rig::PauseCause::Placement: {
            std::string lines = s.placementAfterOutage()
                                    ? "Before the trial goes on, put each robot back where its "
                                      "agent believes it is: "
                                    : "Resumed: ";
            for (std::size_t i = 0; i < s.misplaced().size(); ++i)
                lines += (i ? "; " : "") + s.misplaced()[i];
            faults.push_back({RunCause::Placement, lines});
            break;
        }
        default:
            break;
        }
    }
    return faults;
}

// Drops "tracking lost" when the camera is gone (the same cause: nothing to track) and lists the
// camera instead, first.
void markCameraGone(TeamSnapshot& snap, const std::string& detail) {
    std::erase_if(snap.faults,
                  [](const RunCauseNotice& f) { return f.cause == RunCause::TrackingLost; });
    snap.faults.insert(snap.faults.begin(), RunCauseNotice{RunCause::CameraGone, detail});
}

// A picture of the rig's team for the views (copy-on-publish, as the grid engine's).
std::shared_ptr<TeamSnapshot> rigSnapshot(const RigSetup& setup, const rig::RigTrialSupervisor& s,
                                          EngineState state, int run,
                                          const std::vector<std::optional<GroundPose>>& lastSeen,
                                          const std::vector<std::optional<GroundPose>>& seenNow,
                                          const std::vector<DriveCommand>& commands, bool linkUp) {
    auto snap = std::make_shared<TeamSnapshot>();
    snap->maze = s.maze();
    snap->mode = setup.trial.config.mode;
    snap->state = state;
    snap->run = run;
    snap->tick = s.ticks();
    snap->rig = true;
    snap->pauseCause =
        s.pause() == rig::PauseCause::None ? std::string() : rig::pauseCauseName(s.pause());
    snap->faults = rigFaults(s);
    int id = 0;
    for (const RobotRun& robot : s.robots()) {
        RobotSnapshot r;
        const std::size_t i = static_cast<std::size_t>(id);
        r.id = ++id;
        copyAgentTables(r, robot.agent);
        if (robot.finished) r.target.reset();
        r.trial = std::min(robot.trial, setup.trial.config.trials);
        r.legSteps = robot.legSteps;
        r.legDeadlocks = robot.legDeadlocks;
        r.finished = robot.finished;
        if (i < lastSeen.size() && lastSeen[i]) {
            r.groundPose = lastSeen[i];
            r.heading = lastSeen[i]->heading;
        }
        r.tracked = i < seenNow.size() && seenNow[i].has_value();
        r.linkUp = linkUp;
        r.lastCommand = i < commands.size() ? commandText(commands[i]) : std::string("stop");
        snap->robots.push_back(std::move(r));
    }
    return snap;
}

QString writeCalibration(const QString& dir, int run, const QByteArray& json) {
    if (json.isEmpty() || dir.isEmpty()) return {};
    QSaveFile f(QDir(dir).filePath(QStringLiteral("run-%1-calibration.json").arg(run)));
    if (!f.open(QIODevice::WriteOnly) || f.write(json) != json.size() || !f.commit())
        return QObject::tr("%1: cannot write: %2").arg(f.fileName(), f.errorString());
    return {};
}

} // namespace

// Tracks the hardware camera's frames on its own thread: poses to the supervisor's LatestPoses,
// the newest frame (at most 30 per second, one in flight) to the UI.
class HardwareTracker : public QObject {
    Q_OBJECT
public:
    HardwareTracker(std::shared_ptr<std::atomic<bool>> framePending)
        : framePending_(std::move(framePending)) {
        clock_.start();
    }
    void configure(const RobotMarkerConfig& markers, const CameraGroundMap& h,
                   rig::LatestPoses* poses) {
        markers_ = markers;
        tracker_ = std::make_unique<MarkerTracker>(markers, h);
        poses_ = poses;
    }
    void detach() {
        tracker_.reset();
        poses_ = nullptr;
        found_.clear();
    }
    void setCalibration(const CameraGroundMap& h) {
        if (tracker_) tracker_ = std::make_unique<MarkerTracker>(markers_, h);
    }
    void track(const VideoFrame& frame) {
        if (tracker_ && poses_) {
            const auto t0 = std::chrono::steady_clock::now();
            std::vector<std::optional<GroundPose>> seen;
            for (const RobotObservation& o : tracker_->track(frame.image, frame.timeS))
                seen.push_back(o.found ? std::optional<GroundPose>(o.pose) : std::nullopt);
            found_.resize(seen.size(), 0);
            for (std::size_t i = 0; i < seen.size(); ++i)
                found_[i] += seen[i] ? 1 : 0;
            trackingMs_ =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                    .count();
            poses_->publish(seen);
        }
        // Each robot's fresh poses per second, over windows of at least half a second.
        if (const qint64 ms = clock_.elapsed() - windowStartMs_; ms >= 500) {
            QList<double> rates;
            for (const long n : found_)
                rates << n / (ms / 1000.0);
            found_.assign(found_.size(), 0);
            windowStartMs_ = clock_.elapsed();
            emit posesPerSecond(rates);
        }
        if (clock_.elapsed() - lastFrameMs_ >= kPublishIntervalMs &&
            !framePending_->exchange(true)) {
            lastFrameMs_ = clock_.elapsed();
            emit frameImage(toImage(frame.image), trackingMs_);
        }
    }

signals:
    void frameImage(const QImage& image, double trackingMs);
    void posesPerSecond(const QList<double>& rates);

private:
    std::shared_ptr<std::atomic<bool>> framePending_;
    std::unique_ptr<MarkerTracker> tracker_;
    RobotMarkerConfig markers_;
    rig::LatestPoses* poses_ = nullptr;
    QElapsedTimer clock_;
    qint64 lastFrameMs_ = -1000;
    double trackingMs_ = 0;
    std::vector<long> found_;
    qint64 windowStartMs_ = 0;
};

// ---------------------------------------------------------------------------------------------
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

// ---------------------------------------------------------------------------------------------
// RigEngine: the facade.

RigEngine::RigEngine(RigEngineSettings settings, QObject* parent)
    : QObject(parent), settings_(std::move(settings)) {
    qRegisterMetaType<RigSetup>();
    qRegisterMetaType<EngineState>();
    qRegisterMetaType<TeamSnapshotPtr>();
    qRegisterMetaType<LegRecord>();
    qRegisterMetaType<VideoFrame>();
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

    if (settings_.hardware) {
        tracker_ = new HardwareTracker(framePending_);
        tracker_->moveToThread(&trackingThread_);
        connect(&trackingThread_, &QThread::finished, tracker_, &QObject::deleteLater);
        connect(
            tracker_, &HardwareTracker::frameImage, this,
            [this](const QImage& image, double trackingMs) {
                framePending_->store(false);
                trackingMs_ = trackingMs;
                lastFrameClock_.start();
                // Frames flow again (the capture reconnected): the cause is resolved. One frame is
                // not enough: it may have been in flight when the stream stopped.
                if (cameraDown_ && !framesAgain_.isValid()) framesAgain_.start();
                if (cameraDown_ && framesAgain_.elapsed() >= 200) {
                    cameraDown_ = false;
                    reported_.removeAll(QStringLiteral("camera"));
                    record(tr("camera: frames again"));
                    emit causeCleared(QStringLiteral("camera"));
                }
                emit frameReady(image);
            },
            queued);
        connect(
            tracker_, &HardwareTracker::posesPerSecond, this,
            [this](const QList<double>& rates) { posesPerSecond_ = rates; }, queued);
        trackingThread_.setObjectName(QStringLiteral("tracking"));
        trackingThread_.start();
        // The camera runs from the start: the operator sees it (and can calibrate) before a trial.
        CaptureSettings capture;
        capture.source = parseVideoSource(settings_.camera);
        capture.realTimeFiles = true;
        capture_ = std::make_unique<VideoCaptureSource>(capture);
        connect(capture_.get(), &FrameSource::frameReady, tracker_, &HardwareTracker::track,
                queued);
        connect(capture_.get(), &FrameSource::fpsMeasured, this,
                [this](double fps) { cameraFps_ = fps; });
        // One notice per outage: the capture reports a lost stream once per connection and retries
        // with backoff; while it is down, the supervisor's "tracking lost" pause is the same cause.
        connect(capture_.get(), &FrameSource::error, this, [this](const QString& message) {
            cameraDown_ = true;
            cameraMessage_ = message;
            framesAgain_.invalidate();
            record(tr("camera: %1").arg(message));
            reportOnce(runCauseKey(RunCause::CameraGone),
                       runner_ ? runCauseMessage({RunCause::CameraGone, message.toStdString()})
                               : tr("Camera gone: %1").arg(message));
        });
        connect(capture_.get(), &FrameSource::endOfStream, this, [this] {
            cameraDown_ = true;
            cameraMessage_ = tr("the stream %1 ended").arg(settings_.camera);
            framesAgain_.invalidate();
            reportOnce(runCauseKey(RunCause::CameraGone),
                       tr("Camera gone: %1").arg(cameraMessage_));
        });
        capture_->start();
    }
}

RigEngine::~RigEngine() {
    stopHardware();
    if (capture_) capture_->stop();
    capture_.reset();
    QMetaObject::invokeMethod(worker_, &RigWorker::shutdown, Qt::BlockingQueuedConnection);
    thread_.quit();
    thread_.wait();
    trackingThread_.quit();
    trackingThread_.wait();
}

void RigEngine::setState(EngineState state) {
    if (state == state_) return;
    state_ = state;
    emit stateChanged(state);
}

void RigEngine::reportOnce(const QString& cause, const QString& message) {
    if (reported_.contains(cause)) return;
    reported_ << cause;
    emit errorOccurred(cause, message);
}

void RigEngine::record(const QString& event) {
    if (recorder_) recorder_->post([event](SessionRecorder& r) { return r.recordEvent(event); });
}

void RigEngine::flushRecording() {
    if (recorder_) recorder_->flush();
}

void RigEngine::prepare(const RigSetup& setup) {
    if (settings_.hardware) {
        setup_ = setup;
        return;
    }
    QMetaObject::invokeMethod(
        worker_, [w = worker_, setup] { w->prepare(setup); }, Qt::QueuedConnection);
}

void RigEngine::start() {
    if (settings_.hardware) {
        startHardware();
        return;
    }
    QMetaObject::invokeMethod(worker_, &RigWorker::start, Qt::QueuedConnection);
}

void RigEngine::pause() {
    if (settings_.hardware) {
        // A real robot cannot be frozen mid-drive: pausing the hardware rig stops the run.
        if (state_ == EngineState::Running) stop();
        return;
    }
    QMetaObject::invokeMethod(worker_, &RigWorker::pause, Qt::QueuedConnection);
}

void RigEngine::stop() {
    if (settings_.hardware) {
        if (state_ == EngineState::Running) {
            stopHardware();
            setState(EngineState::Stopped);
        }
        return;
    }
    QMetaObject::invokeMethod(worker_, &RigWorker::stop, Qt::QueuedConnection);
}

void RigEngine::emergencyStop() {
    emit emergencyStopRequested();
    if (settings_.hardware) {
        // Straight to the radio (stop frames to all robots) and to the supervisor.
        if (link_) link_->setEmergencyStop(true);
        if (runner_) runner_->setEmergencyStop(true);
        record(tr("E-STOP"));
        setState(EngineState::EmergencyStopped);
        return;
    }
    QMetaObject::invokeMethod(worker_, &RigWorker::emergencyStop, Qt::QueuedConnection);
}

void RigEngine::setTimeScale(double timeScale) {
    QMetaObject::invokeMethod(
        worker_, [w = worker_, timeScale] { w->setTimeScale(timeScale); }, Qt::QueuedConnection);
}

void RigEngine::setCalibration(const CameraGroundMap& h) {
    if (setup_) setup_->calibration = h;
    if (tracker_)
        QMetaObject::invokeMethod(
            tracker_, [t = tracker_, h] { t->setCalibration(h); }, Qt::QueuedConnection);
    QMetaObject::invokeMethod(
        worker_, [w = worker_, h] { w->setCalibration(h); }, Qt::QueuedConnection);
}

void RigEngine::resumeSession(const QString& directory) {
    if (!settings_.hardware) {
        QMetaObject::invokeMethod(
            worker_, [w = worker_, directory] { w->resumeSession(directory); },
            Qt::QueuedConnection);
        return;
    }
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
    startHardware(&*resume);
}

void RigEngine::setCameraGone(bool gone) {
    QMetaObject::invokeMethod(
        worker_, [w = worker_, gone] { w->setCameraGone(gone); }, Qt::QueuedConnection);
}

void RigEngine::setTrackingDropout(int robot, int keepOneIn) {
    QMetaObject::invokeMethod(
        worker_, [w = worker_, robot, keepOneIn] { w->setTrackingDropout(robot, keepOneIn); },
        Qt::QueuedConnection);
}

void RigEngine::setLinkCut(bool cut) {
    QMetaObject::invokeMethod(
        worker_, [w = worker_, cut] { w->setLinkCut(cut); }, Qt::QueuedConnection);
}

// The hardware rig: the camera (already running) tracked on its thread into LatestPoses, the serial
// radio on its thread, the supervisor on the engine thread (rig::RigTrialRunner, as `run --rig
// hardware`); the runner's cycle observer publishes snapshots at most 30 times a second.
void RigEngine::startHardware(const SessionResume* resume) {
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
    stopHardware();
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
    RobotMarkerConfig used = settings_.markers;
    used.robots.resize(static_cast<std::size_t>(t.config.robots));
    // A pose older than half a second is lost: the trial pauses.
    poses_ = std::make_unique<rig::LatestPoses>(t.config.robots, 0.5);
    QMetaObject::invokeMethod(
        tracker_,
        [trk = tracker_, used, h = *setup_->calibration, p = poses_.get()] {
            trk->configure(used, h, p);
        },
        Qt::BlockingQueuedConnection);

    radio::RadioLinkSettings radio;
    radio.portName = settings_.serial;
    radio.baud = settings_.baud;
    radio.robots = t.config.robots;
    link_ = std::make_unique<radio::RadioLink>(radio);
    // The port's own words ("cannot open /dev/ttyUSB0: No such file or directory", "the port went
    // away") are the detail of the link-lost line, not a line of their own: one cause, one line.
    radioMessage_.clear();
    connect(link_.get(), &radio::RadioLink::errorOccurred, this, [this](const QString& message) {
        radioMessage_ = message.startsWith(QLatin1String("radio: ")) ? message.mid(7) : message;
        record(tr("radio: %1").arg(radioMessage_));
    });
    connect(link_.get(), &radio::RadioLink::connected, this, [this] { radioMessage_.clear(); });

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

    rig::RigTrialRunnerSettings runnerSettings;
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
    };
    auto gate = std::make_shared<Gate>();
    gate->clock.start();
    const bool recording = recorder_ != nullptr;
    const std::shared_ptr<std::atomic<bool>> due = checkpointDue_;
    checkpointSink_ = std::make_unique<QObject>();
    QObject* sink = checkpointSink_.get();
    const RigSetup setup = *setup_;
    const int run = run_;
    radio::RadioLink* link = link_.get();
    runnerSettings.onCycle = [this, gate, setup, run, link, recording, due,
                              sink](const rig::RigTrialSupervisor& s,
                                    const std::vector<std::optional<GroundPose>>& seen,
                                    const std::vector<DriveCommand>& commands) {
        // The control rate counts the cycles whose commands can reach the robots: none while the
        // link is down.
        if (link->isConnected()) ++gate->cycles;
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
                sink,
                [this, run, config = setup.trial.config,
                 text = std::make_shared<const std::string>(writeCheckpoint(s.team()))] {
                    if (!recorder_ || run != run_) return;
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
            gate->lastSeen, seen, commands, link->isConnected());
        snap->controlRate = gate->rate;
        snap->ticksPerSecond = gate->decisions;
        snap->planningStepsPerSecond = gate->decisions * static_cast<double>(s.robots().size()) *
                                       setup.trial.config.params.planningSteps;
        for (RobotSnapshot& r : snap->robots)
            r.stepsPerSecond = gate->rate;
        QMetaObject::invokeMethod(
            this,
            [this, snap] {
                // The camera's rates are known on this (the UI) thread.
                snap->cameraFps = cameraDown_ ? 0.0 : cameraFps_;
                if (cameraDown_) markCameraGone(*snap, cameraMessage_.toStdString());
                for (RunCauseNotice& f : snap->faults)
                    if (f.cause == RunCause::LinkLost) f.detail = radioMessage_.toStdString();
                snap->trackingMsPerFrame = trackingMs_;
                // No frame for a second: the tracker has nothing to count, so no robot has fresh
                // poses.
                const bool frames = lastFrameClock_.isValid() && lastFrameClock_.elapsed() < 1000;
                for (std::size_t i = 0; i < snap->robots.size(); ++i)
                    snap->robots[i].posesPerSecond =
                        frames && static_cast<qsizetype>(i) < posesPerSecond_.size()
                            ? posesPerSecond_[static_cast<qsizetype>(i)]
                            : 0.0;
                emit snapshotReady(TeamSnapshotPtr(snap));
            },
            Qt::QueuedConnection);
    };
    runner_ = std::make_unique<rig::RigTrialRunner>(std::move(supervisor), *poses_, *link_,
                                                    runnerSettings);
    connect(runner_.get(), &rig::RigTrialRunner::legEnded, this, [this](const LegRecord& leg) {
        if (recorder_) recorder_->post([leg](SessionRecorder& r) { return r.recordLeg(leg); });
        checkpointDue_->store(true);
        emit legEnded(leg);
    });
    // Recorded here; the window lists every fault from the snapshots. The camera is inferred: a
    // "tracking lost" while no frame has reached the UI for as long as the poses have been stale
    // is the camera's, whichever of this pause and the capture's own report comes first.
    connect(runner_.get(), &rig::RigTrialRunner::pauseChanged, this, [this](rig::PauseCause cause) {
        record(cause == rig::PauseCause::None
                   ? tr("rig resumed")
                   : tr("rig paused: %1").arg(rig::pauseCauseName(cause)));
        if (cause == rig::PauseCause::TrackingLost &&
            (cameraDown_ || !lastFrameClock_.isValid() || lastFrameClock_.elapsed() > 400)) {
            if (!cameraDown_) cameraMessage_ = tr("no frames from %1").arg(settings_.camera);
            cameraDown_ = true;
            framesAgain_.invalidate();
            reportOnce(runCauseKey(RunCause::CameraGone),
                       runCauseMessage({RunCause::CameraGone, cameraMessage_.toStdString()}));
        }
    });
    connect(runner_.get(), &rig::RigTrialRunner::finished, this, [this] {
        record(tr("run %1 finished").arg(run_));
        setState(EngineState::Finished);
    });
    link_->connectToPort();
    runner_->start();
    setState(EngineState::Running);
    if (resume) {
        emit sessionResumed(setup_->trial, run_, resume->executor ? resume->executor->ticks() : 0);
        for (const LegRecord& leg : resume->keptLegs)
            if (leg.run == run_) emit legEnded(leg);
    }
    emit runStarted(run_, recorder_ ? recorder_->directory() : QString());
}

void RigEngine::stopHardware() {
    // The runner sends stop to every robot and waits for its thread; then the radio closes. Queued
    // leg rows die with the runner, so queued checkpoints die with them (the sink).
    runner_.reset();
    checkpointSink_.reset();
    link_.reset();
    if (tracker_ && poses_)
        QMetaObject::invokeMethod(
            tracker_, [t = tracker_] { t->detach(); }, Qt::BlockingQueuedConnection);
    poses_.reset();
}

} // namespace coopdyna

#include "RigEngine.moc"
