// Runs the grid executor on the engine thread: start / pause / step / stop / E-STOP, a tick rate,
// immutable snapshots for the UI at most 30 times a second; the session (run numbers, recording on
// the recorder thread, checkpoints, resume, causes reported once) is a RunLedger, as the rig's.
#pragma once

#include "MazeChangeSchedule.h"
#include "RunCauseText.h"
#include "RunLedger.h"
#include "TeamSnapshot.h"
#include "TrialSetup.h"
#include "replay/RunRecording.h"

#include <QElapsedTimer>
#include <QObject>
#include <atomic>
#include <memory>
#include <optional>

class QTimer;

namespace coopdyna {

class EngineWorker : public QObject {
    Q_OBJECT
public:
    // `abort` is set by the UI thread on E-STOP so that a batch of ticks ends at once (the only
    // state shared between the threads; everything else goes through queued signals).
    explicit EngineWorker(std::shared_ptr<std::atomic<bool>> abort, QObject* parent = nullptr);
    ~EngineWorker() override;

    static constexpr int kPublishIntervalMs = 33;      // at most 30 snapshots per second
    static constexpr int kCheckpointIntervalMs = 1000; // between checkpoints after legs end

public slots:
    void setSetup(const coopdyna::TrialSetup& setup);
    void start();
    void pause();
    void step();
    void stop();
    void emergencyStop();
    // Releases a latched E-STOP: the held run goes on from the tick it stood at ("resumed
    // cause=estop" in events.log); Start and Step do nothing while it is latched.
    void releaseEmergencyStop();
    // Ticks per second; <= 0: as fast as possible.
    void setTicksPerSecond(double ticksPerSecond);
    // Continues the run recorded in `sessionDirectory` from its checkpoint (SessionResume.h) and
    // records on into that folder. A bad folder is reported (errorOccurred, RunCause::Resume) and
    // changes nothing, on disk or here.
    void resumeSession(const QString& sessionDirectory);
    // The operator's edit of the world during a run (issue 29): applied before the next tick, or
    // once the team's slowest robot begins its next trial; a later request replaces one still
    // waiting (the maze is the whole world). Checked against the team where it then stands
    // (checkRunChange): mazeChangeRefused, or mazeChangeApplied and an events.log line.
    void changeMaze(const coopdyna::MazeChangeRequest& request);

public:
    // Tests, from any thread once the engine is idle: the session's recording threads.
    RunLedger& session() { return *session_; }

signals:
    void stateChanged(coopdyna::EngineState state);
    void snapshotReady(coopdyna::TeamSnapshotPtr snapshot);
    void legEnded(coopdyna::LegRecord leg);
    void runStarted(int run, QString sessionDirectory);
    void emergencyStopped();
    // A session was resumed: its maze and settings (the recording folder in `setup`), and the run.
    void sessionResumed(coopdyna::TrialSetup setup, int run, long tick);
    // `cause` groups repeats so the UI reports each cause once.
    void errorOccurred(coopdyna::RunCause cause, QString message);
    // The edit did not take effect (why); `running` is the world the run goes on in.
    void mazeChangeRefused(QString why, coopdyna::Maze running);
    // An edit took effect before tick `tick` + 1 (`text`: its cells, for the operator).
    void mazeChangeApplied(long tick, QString text);

private:
    bool beginRun();
    void finishResume(const QString& sessionDirectory, std::shared_ptr<SessionResume> resume,
                      const QString& error);
    void attachExecutor();
    void checkpoint(bool force = false);
    void beginRunning();
    void onTimer();
    void tickOnce();
    // Before a tick: the recorded changes due now (a resumed session's), then the operator's.
    void applyDueChanges();

    void setState(EngineState state);
    void publish();
    void restartClock();
    void record(const SessionEvent& event) { session_->record(event); }
    void recordFinished();
    // A run is going, paused, or held by a latched E-STOP.
    bool active() const {
        return state_ == EngineState::Running || state_ == EngineState::Paused || latched_;
    }
    // The run's recording.log (docs/recording.md): attached to the executor when the session is
    // recorded (`restored`: a resume's checkpoint), its records posted at each publish.
    void attachRecording(const std::string* restored);
    void flushRecording();

    std::shared_ptr<std::atomic<bool>> abort_;
    QTimer* timer_; // a child: it moves to the engine thread with the worker
    std::optional<TrialSetup> setup_;
    std::unique_ptr<GridExecutor> executor_;
    std::unique_ptr<replay::RunRecording> recording_; // executor_'s observer while recorded
    // The operator's edit waiting for its point, and a resumed session's recorded changes.
    MazeChangeSchedule changes_;
    RunLedger* session_;          // a child: it moves to the engine thread with the worker
    bool legEndedInTick_ = false; // a checkpoint may follow a tick in which a leg ended
    QElapsedTimer checkpointClock_;
    std::vector<double> headings_;
    EngineState state_ = EngineState::Idle;
    bool latched_ = false; // the E-STOP holds a run (releaseEmergencyStop continues it)
    EngineState stateBeforeStop_ = EngineState::Idle;
    double ticksPerSecond_ = 20;

    QElapsedTimer clock_; // since the last start / resume / speed change
    long ticksSinceClock_ = 0;
    QElapsedTimer publishClock_;
    long windowTicks_ = 0;
    double windowPlanningSteps_ = 0;
    double ticksPerSecondMeasured_ = 0;
    double planningPerSecondMeasured_ = 0;
};

} // namespace coopdyna
