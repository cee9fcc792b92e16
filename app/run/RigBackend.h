// The UI thread's session on the closed-loop rig (paper, sections 3.2-3.4): one rig::Rig, the
// in-process simulated rig (the default) or the hardware rig (camera, tracker, serial radio) by
// options, with one run lifecycle for both: start, pause, stop, E-STOP, resume from a checkpoint,
// the session recording and its checkpoints (on the recorder thread), each cause reported once
// (the session's bookkeeping is a RunLedger, as the grid executor's).
#pragma once

#include "MazeChangeSchedule.h"
#include "RigSetup.h"
#include "RunBackend.h"
#include "RunCauseText.h"
#include "RunLedger.h"
#include "TeamSnapshot.h"
#include "files/SessionEventLog.h"
#include "rig/Rig.h"

#include <QElapsedTimer>
#include <QImage>
#include <QList>
#include <QObject>
#include <QStringList>
#include <QThread>
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>

namespace coopdyna {

namespace rig {
class HardwareRig;
}
class SimulatedStationRig;
struct SessionResume;

class RigBackend : public RunBackend {
    Q_OBJECT
public:
    // Hardware: the camera starts at once (the operator sees it, and can calibrate, before a run).
    explicit RigBackend(RigBackendSettings settings, QObject* parent = nullptr);
    // On a rig of the caller's (tests: a scripted rig); `settings` for the rest.
    RigBackend(RigBackendSettings settings, std::unique_ptr<rig::Rig> rig,
               QObject* parent = nullptr);
    ~RigBackend() override; // stops the robots and waits for the threads; never terminate()

    const RigBackendSettings& settings() const { return settings_; }
    bool hardware() const { return settings_.hardware; }
    EngineState state() const override { return state_; }
    BackendTraits traits() const override;

    // The rig shows the team's robots before a run (rig::Rig::show): the simulated rig at their
    // homes, the hardware rig where its camera sees them (once calibrated), with its radio link
    // open (issue 27). After a run the table keeps the stopped robots until the arena or the team
    // changes.
    void prepare(const RigSetup& setup) override;
    // The same as prepare: the rig shows the robots before a run.
    void preview(const RigSetup& setup) override { prepare(setup); }
    void start() override;
    // The simulated rig freezes with the trial; the hardware rig holds every robot where it
    // stands (stop frames) and goes on from there on Start (issue 27). A rig that can do neither
    // (Rig::canPause false) stops the run.
    void pause() override;
    // Returns at once on either rig (hardware: the runner and the radio link end on the rig's
    // teardown thread). Checkpointed when every robot stands in its cell, so Resume goes on there.
    void stop() override;
    // Latches while a trial goes (the run is held); releaseEmergencyStop continues that run,
    // Stop ends it.
    void emergencyStop() override;
    void releaseEmergencyStop() override;
    bool emergencyStopLatched() const override { return latched_; }
    void setTimeScale(double timeScale);
    double timeScale() const { return timeScale_; }
    // The time scale (the hardware rig runs in real time: ignored there).
    void setSpeed(double timeScale) override { setTimeScale(timeScale); }
    // The operator's edit of the world during a run (issue 29): applied on the rig's thread right
    // before a decision, when every robot stands in its cell (MazeChangeSchedule, checkRunChange
    // against the team there); mazeChangeApplied and an events.log line, or mazeChangeRefused.
    void changeMaze(const MazeChangeRequest& request) override;
    // Recovery in place (issue 27): while the trial waits for the robots to be placed, the agents
    // go on from where the camera sees them (RigTrialSupervisor::acceptTrackedCells): an
    // events.log line and placementAccepted, or errorOccurred(Placement, why).
    void acceptTrackedCells() override;
    void setCalibration(const CameraGroundMap& imageToGround) override;
    void setCameraGone(bool gone);                     // simulated rig only (drill)
    void setLinkCut(bool cut);                         // simulated rig only (drill)
    void setTrackingDropout(int robot, int keepOneIn); // simulated rig only (drill)
    // Continues a recorded rig session from its checkpoint (the files are read on a worker thread;
    // simulated: every robot placed in its checkpoint cell; hardware: no robot drives until every
    // one is in it). sessionResumed, or an error.
    void resumeSession(const QString& directory) override;
    // Blocks until the recorder has written everything posted so far (tests, shutdown).
    void flushRecording();
    // The hardware rig's devices (tests, benchmarks), or nullptr on the simulated rig.
    rig::HardwareRig* hardwareRig() const;
    // The thread that read the last resumed session's files (tests).
    QString resumeReadThread() const { return session_->resumeReadThread(); }
    // The session's bookkeeping (tests: which threads wrote, and made the checkpoint texts).
    RunLedger& session() { return *session_; }

private:
    void connectRig();
    void startTrial(const SessionResume* resume);
    void finishResume(const QString& directory, std::shared_ptr<SessionResume> resume,
                      const QString& error);
    // Ends the trial (`type` Paused or Stopped, for `cause`): recorded with the decision it ended
    // at, and a checkpoint when every robot stands in its cell.
    std::function<void(const rig::RigTrialSupervisor&)> lastLook(SessionEventType type,
                                                                 RunCause cause);
    // Ends the trial; with a cause, it takes the last look (none: a trial that ended itself).
    void stopTrial(std::optional<RunCause> cause);
    // The operator's Stop, now (stop() waits for the drives under way), and its end once the
    // cycle observer saw trial `trial`'s team held in its cells.
    void stopNow();
    void finishStop(long trial);
    void setState(EngineState state);
    // The radio link is down while no trial names it (radioMessage_ says why), once per cause.
    void reportLinkDown();
    void reportOnce(RunCause cause, const QString& message) {
        session_->reportOnce(cause, message);
    }
    // An events.log line, written on the recorder's thread.
    void record(const SessionEvent& event) { session_->record(event); }
    void onFrame(const VideoFrame& frame, double trackingMs);
    void onPause(rig::PauseCause cause);
    // The cycle observer (on the rig's thread): snapshots at most 30 times a second, and the
    // checkpoints between steps after legs end (RigCycleObserver.cpp).
    rig::RigTrialRunnerSettings observer(bool recording);
    void publish(const std::shared_ptr<TeamSnapshot>& snap, long trial);

    // The supervisor's hook before each decision (on the rig's thread): the maze changes due, and
    // the team's checkpoint text kept as the last decision boundary (BoundaryCheckpoint).
    void attachBeforeDecision(rig::RigTrialSupervisor& supervisor, const SessionResume* resume);

    RigBackendSettings settings_;
    // The edits waiting for their decision, shared with the rig's thread.
    struct LockedMazeChanges {
        std::mutex mutex;
        MazeChangeSchedule schedule;
    };
    std::shared_ptr<LockedMazeChanges> changes_ = std::make_shared<LockedMazeChanges>();
    // The team right before the decision being driven (written and read on the rig's thread:
    // the hook and a stop's last look); empty while the texts are too big to keep each decision.
    struct BoundaryCheckpoint {
        std::mutex mutex;
        CheckpointTextPtr text;
        long ticks = -1;
        std::size_t lastBytes = 0;
    };
    std::shared_ptr<BoundaryCheckpoint> boundary_ = std::make_shared<BoundaryCheckpoint>();
    std::unique_ptr<rig::Rig> rig_;
    SimulatedStationRig* sim_ = nullptr; // rig_, when it is the simulated rig
    EngineState state_ = EngineState::Idle;
    // The state the snapshots show, read by the observer on the rig's thread.
    std::shared_ptr<std::atomic<EngineState>> shownState_ =
        std::make_shared<std::atomic<EngineState>>(EngineState::Idle);
    std::optional<RigSetup> setup_;
    // The run and trial numbers, the recorder thread, the resume reader, the causes reported.
    // Which trial: what the rig thread queued for an earlier (stopped) trial is dropped (a
    // checkpoint still queued goes with the leg rows queued before it).
    RunLedger* session_; // a child
    // Set on this thread when a leg ended; the rig thread's cycle then checkpoints between steps.
    std::shared_ptr<std::atomic<bool>> checkpointDue_ = std::make_shared<std::atomic<bool>>(false);
    bool trialActive_ = false;
    bool latched_ = false;     // the E-STOP holds the trial (releaseEmergencyStop continues it)
    bool stopPending_ = false; // Stop waits for the drives under way (finishStop)
    // The trial whose Stop waits (read by the cycle observer on the rig's thread), or -1.
    std::shared_ptr<std::atomic<long>> stopAtStep_ = std::make_shared<std::atomic<long>>(-1);
    EngineState stateBeforeStop_ = EngineState::Idle;
    std::optional<RunCause> rigPause_; // what holds the robots, as events.log last said
    double cameraFps_ = 0;             // as the camera measures it
    double trackingMs_ = 0;            // the tracker's time for the newest frame
    QList<double> posesPerSecond_;     // per robot, as the tracker counts them
    bool cameraDown_ = false;          // the camera lost its stream and no frame came since
    QString cameraMessage_;            // why the camera is down (the camera's words)
    QString radioMessage_;             // why the radio is down (the port's words), until it is up
    QElapsedTimer lastFrameClock_;     // since the tracker's last frame reached the UI
    QElapsedTimer framesAgain_;        // since the first frame after the camera went down
    double timeScale_ = 1.0;
};

} // namespace coopdyna
