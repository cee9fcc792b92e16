// RigBackend's side of the rig's reports, for either rig: camera and radio causes (each reported
// once), legs to the recorder, and the cycle observer that makes snapshots and checkpoints on the
// rig's thread.
#include "RigBackend.h"
#include "RigSnapshot.h"
#include "rig/RigRecording.h"

#include <algorithm>
#include <deque>

namespace coopdyna {

void RigBackend::connectRig() {
    rig::Rig* rig = rig_.get();
    connect(rig, &rig::Rig::displayFrame, this, &RigBackend::onFrame);
    connect(rig, &rig::Rig::posesPerSecond, this,
            [this](const QList<double>& rates) { posesPerSecond_ = rates; });
    connect(rig, &rig::Rig::cameraFps, this, [this](double fps) { cameraFps_ = fps; });
    // One notice per outage: the camera reports a lost stream once per connection and retries;
    // while it is down, the supervisor's "tracking lost" pause is the same cause.
    connect(rig, &rig::Rig::cameraError, this, [this](const QString& message) {
        cameraDown_ = true;
        cameraMessage_ = message;
        framesAgain_.invalidate();
        record(sessionEvent(SessionEventType::Fault, RunCause::CameraGone,
                            tr("camera: %1").arg(message)));
        reportOnce(RunCause::CameraGone,
                   trialActive_ || sim_
                       ? runCauseMessage({RunCause::CameraGone, message.toStdString()})
                       : tr("Camera gone: %1").arg(message));
    });
    connect(rig, &rig::Rig::cameraEnded, this, [this] {
        cameraDown_ = true;
        cameraMessage_ = tr("the stream %1 ended").arg(settings_.camera);
        framesAgain_.invalidate();
        reportOnce(RunCause::CameraGone, tr("Camera gone: %1").arg(cameraMessage_));
    });
    // The port's own words ("cannot open /dev/ttyUSB0: No such file or directory", "the port went
    // away") are the detail of the link-lost line, not a line of their own: one cause, one line.
    connect(rig, &rig::Rig::radioError, this, [this](const QString& message) {
        radioMessage_ = message.startsWith(QLatin1String("radio: ")) ? message.mid(7) : message;
        record(sessionEvent(SessionEventType::Fault, RunCause::LinkLost,
                            tr("radio: %1").arg(radioMessage_)));
        // A running trial names it in its snapshots' faults (the window shows them while it
        // runs); before Start (the hardware rig opens its link once the robots are shown), after
        // a run and while it is held, this is the line that says it.
        if (state_ != EngineState::Running) reportLinkDown();
    });
    connect(rig, &rig::Rig::radioConnected, this, [this] {
        if (radioMessage_.isEmpty()) return;
        radioMessage_.clear();
        session_->clearReported(RunCause::LinkLost);
        // While a trial runs its snapshots clear the line, with the state label.
        if (state_ != EngineState::Running) emit causeCleared(RunCause::LinkLost);
    });
    connect(rig, &rig::Rig::legEnded, this, [this](const LegRecord& leg) {
        if (leg.run != session_->run()) return; // an earlier run's, queued before its stop
        session_->recordLeg(leg);
        checkpointDue_->store(true);
        emit legEnded(leg);
    });
    connect(rig, &rig::Rig::pauseChanged, this, &RigBackend::onPause);
    connect(rig, &rig::Rig::trialRefused, this, [this](const QString& message) {
        emit errorOccurred(RunCause::Setup, tr("Cannot run on the rig: %1").arg(message));
        if (!trialActive_) return; // the preview's
        record(sessionEvent(SessionEventType::Stopped, RunCause::Setup,
                            tr("Cannot run on the rig: %1").arg(message)));
        trialActive_ = false;
        session_->nextTrial();
        setState(EngineState::Stopped);
    });
    connect(rig, &rig::Rig::finished, this, [this] {
        if (!trialActive_) return;
        stopPending_ = false; // it ended by itself first
        stopAtStep_->store(-1);
        record(sessionEvent(SessionEventType::Finished, RunCause::Finished,
                            tr("run %1 finished").arg(session_->run()))
                   .with("run", session_->run()));
        if (!session_->recording()) return setState(EngineState::Finished);
        // Finished once the session's files are: the end's checkpoint (queued before this) counts
        // every row.
        session_->afterWrites([this, trial = session_->trial()] {
            if (trial == session_->trial()) setState(EngineState::Finished);
        });
    });
}

void RigBackend::reportLinkDown() {
    reportOnce(RunCause::LinkLost,
               tr("Radio link down (%1): no robot can be reached; the port is tried again")
                   .arg(radioMessage_));
}

// A copy of the newest frame, for display only (the tracker has it already on the rig's thread).
void RigBackend::onFrame(const VideoFrame& frame, double trackingMs) {
    rig_->displayFrameTaken();
    trackingMs_ = trackingMs;
    lastFrameClock_.start();
    // Frames flow again (the camera reconnected): the cause is resolved. One frame is not enough:
    // it may have been in flight when the stream stopped.
    if (cameraDown_ && !framesAgain_.isValid()) framesAgain_.start();
    if (cameraDown_ && framesAgain_.elapsed() >= 200) {
        cameraDown_ = false;
        session_->clearReported(RunCause::CameraGone);
        record(sessionEvent(SessionEventType::Cleared, RunCause::CameraGone,
                            tr("camera: frames again")));
        emit causeCleared(RunCause::CameraGone);
    }
    emit frameReady(toImage(frame.image));
}

// Recorded here; the window lists every fault from the snapshots. The camera is inferred: a
// "tracking lost" while no frame has reached the UI for as long as the poses have been stale is
// the camera's, whichever of this pause and the camera's own report comes first.
void RigBackend::onPause(rig::PauseCause cause) {
    if (!trialActive_) return;
    if (cause == rig::PauseCause::TrackingLost && !sim_ &&
        (cameraDown_ || !lastFrameClock_.isValid() || lastFrameClock_.elapsed() > 400)) {
        if (!cameraDown_) cameraMessage_ = tr("no frames from %1").arg(settings_.camera);
        cameraDown_ = true;
        framesAgain_.invalidate();
        reportOnce(RunCause::CameraGone,
                   runCauseMessage({RunCause::CameraGone, cameraMessage_.toStdString()}));
    }
    // In events.log a "tracking lost" while the camera is down is the camera's, as in the banner.
    std::optional<RunCause> now = rig::runCauseOf(cause);
    if (now == RunCause::TrackingLost && cameraDown_) now = RunCause::CameraGone;
    // Recorded as what they are by the session (the E-STOP's hold, the operator's pause).
    if (now == RunCause::EmergencyStop || now == RunCause::OperatorPause) return;
    if (!now && !rigPause_) return; // nothing held the robots
    record(pauseChangeEvent(now, rigPause_,
                            now ? tr("rig paused: %1")
                                      .arg(now == RunCause::CameraGone
                                               ? runCauseTitle(*now)
                                               : QString::fromLatin1(rig::pauseCauseName(cause)))
                                : tr("rig resumed")));
}

void RigBackend::publish(const std::shared_ptr<TeamSnapshot>& snap, long trial) {
    if (trial != session_->trial()) return; // an earlier trial's, queued before its stop
    // The camera's rates are known on this (the UI) thread.
    snap->cameraFps = cameraDown_ ? 0.0 : cameraFps_;
    if (cameraDown_) markCameraGone(*snap, cameraMessage_.toStdString());
    for (RunCauseNotice& f : snap->faults)
        if (f.cause == RunCause::LinkLost) f.detail = radioMessage_.toStdString();
    snap->trackingMsPerFrame = trackingMs_;
    snap->timeScale = timeScale_;
    snap->rigCameraFps = snap->cameraFps / timeScale_;
    snap->rigControlRate = snap->controlRate / timeScale_;
    // No frame for a second: the tracker has nothing to count, so no robot has fresh poses.
    const bool frames = lastFrameClock_.isValid() && lastFrameClock_.elapsed() < 1000;
    for (std::size_t i = 0; i < snap->robots.size(); ++i)
        snap->robots[i].posesPerSecond =
            frames && static_cast<qsizetype>(i) < posesPerSecond_.size()
                ? posesPerSecond_[static_cast<qsizetype>(i)]
                : 0.0;
    emit snapshotReady(TeamSnapshotPtr(snap));
}

// On the rig's thread after every control cycle (and, on the simulated rig, every preview frame).
rig::RigTrialRunnerSettings RigBackend::observer(bool recording) {
    struct Gate {
        QElapsedTimer clock;
        qint64 last = -1000;
        std::vector<std::optional<GroundPose>> lastSeen;
        qint64 windowStart = 0;
        long cycles = 0, ticks0 = 0;
        double rate = 0, decisions = 0, windowSeconds = 0;
        qint64 lastCheckpoint = -kRigCheckpointIntervalMs;
        long checkpointTicks = -1;        // the decisions the last checkpoint counted
        std::deque<qint64> decisionTimes; // when each decision of the rate's window was seen
        long ticksSeen = -1;
        qint64 firstCycle = -1;
        bool wasStopped = false;
    };
    auto gate = std::make_shared<Gate>();
    gate->clock.start();
    rig::RigTrialRunnerSettings settings;
    settings.onCycle = [this, gate, setup = *setup_, run = session_->run(),
                        trial = session_->trial(), recording, due = checkpointDue_,
                        stopAt = stopAtStep_, shown = shownState_,
                        rig = rig_.get()](const rig::RigTrialSupervisor& s,
                                          const std::vector<std::optional<GroundPose>>& seen,
                                          const std::vector<DriveCommand>& commands) {
        const EngineState state = shown->load();
        const bool linkUp = rig->linkUp();
        // The operator's Stop waits for the team to stand in its cells (or for anything that
        // holds it there: a fault, an E-STOP, the end).
        if (long pending = trial;
            stopAt->load() == trial &&
            (s.heldBeforeDecision() || s.pause() != rig::PauseCause::None || s.finished()) &&
            stopAt->compare_exchange_strong(pending, -1))
            QMetaObject::invokeMethod(
                this, [this, trial] { finishStop(trial); }, Qt::QueuedConnection);
        // The control rate counts the cycles whose commands can reach the robots: none while the
        // link is down, none outside a running trial.
        if (linkUp && state == EngineState::Running) ++gate->cycles;
        // An E-STOP (or a finished run) between steps is a consistency point too; otherwise the
        // first cycle with no drive active after a leg ended or any decision was made, at most
        // once a second (issue 27: after legs only, a long first leg kept nothing; its text comes
        // to the UI thread queued behind the legs it counts, and is posted to the recorder after
        // them).
        const bool stopped = s.emergencyStop() || s.finished();
        const bool stopping = stopped && !gate->wasStopped;
        gate->wasStopped = stopped;
        const bool moved = due->load() || s.ticks() != gate->checkpointTicks;
        if (recording && s.betweenSteps() && !s.awaitingPlacement() &&
            (stopping ||
             (moved && gate->clock.elapsed() - gate->lastCheckpoint >= kRigCheckpointIntervalMs))) {
            gate->lastCheckpoint = gate->clock.elapsed();
            gate->checkpointTicks = s.ticks();
            due->store(false);
            QMetaObject::invokeMethod(
                this,
                [this, run, trial, text = checkpointText(s.team())] {
                    session_->postCheckpoint(run, trial, text);
                },
                Qt::QueuedConnection);
        }
        // recording.log (docs/recording.md): the decisions, poses and checkpoints, in batches.
        if (rig::RigRecording* tap = rig::RigRecording::of(s)) {
            tap->afterCycle(s, seen);
            if (s.finished()) tap->atEnd(s);
            if (std::string text = tap->takeDue(s.finished()); !text.empty())
                QMetaObject::invokeMethod(
                    this, [this, text = std::move(text)] { session_->recordDecisions(text); },
                    Qt::QueuedConnection);
        }
        gate->lastSeen.resize(seen.size());
        for (std::size_t i = 0; i < seen.size(); ++i)
            if (seen[i]) gate->lastSeen[i] = seen[i];
        const qint64 now = gate->clock.elapsed();
        if (gate->firstCycle < 0) gate->firstCycle = now;
        if (gate->ticksSeen >= 0)
            for (long t = gate->ticksSeen; t < s.ticks(); ++t)
                gate->decisionTimes.push_back(now);
        gate->ticksSeen = s.ticks();
        while (!gate->decisionTimes.empty() &&
               now - gate->decisionTimes.front() > kRigDecisionRateWindowMs)
            gate->decisionTimes.pop_front();
        if (now - gate->windowStart >= 500) {
            const double sec = (now - gate->windowStart) / 1000.0;
            gate->rate = gate->cycles / sec;
            // Decisions come a few a second or fewer: counted over a long window, not 0.5 s.
            const qint64 window = std::min(kRigDecisionRateWindowMs, now - gate->firstCycle);
            gate->windowSeconds = window / 1000.0;
            gate->decisions = window > 0 ? gate->decisionTimes.size() / gate->windowSeconds : 0.0;
            gate->cycles = 0;
            gate->ticks0 = s.ticks();
            gate->windowStart = now;
        }
        if (now - gate->last < kPublishIntervalMs && !s.finished()) return;
        gate->last = now;
        auto snap = rigSnapshot(setup, s, state, run, gate->lastSeen, seen, commands, linkUp);
        const bool running = state == EngineState::Running;
        // A stopped trial waits for nothing.
        if (!running && state != EngineState::EmergencyStopped) snap->faults.clear();
        snap->controlRate = running ? gate->rate : 0.0;
        snap->ticksPerSecond = running ? gate->decisions : 0.0;
        snap->rateWindowSeconds = gate->windowSeconds;
        int active = 0;
        for (const RobotRun& r : s.robots())
            active += r.finished ? 0 : 1;
        snap->planningStepsPerSecond =
            snap->ticksPerSecond * active * setup.trial.config.params.planningSteps;
        if (s.autoPlanning()) { // `--planning auto`: what the planning thread did, all robots
            snap->planningStepsPerSecond = 0;
            for (const RobotSnapshot& r : snap->robots)
                snap->planningStepsPerSecond += running ? r.planningPerSecond.value_or(0) : 0;
        }
        for (RobotSnapshot& r : snap->robots)
            r.stepsPerSecond = snap->controlRate;
        QMetaObject::invokeMethod(
            this, [this, snap, trial] { publish(snap, trial); }, Qt::QueuedConnection);
    };
    return settings;
}

} // namespace coopdyna
