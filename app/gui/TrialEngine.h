// The UI thread's handle on the engine: owns the engine thread and its worker, forwards commands
// queued, and routes E-STOP at once to everything connected to `emergencyStopRequested` (the
// radio).
#pragma once

#include "EngineWorker.h"

#include <QObject>
#include <QThread>
#include <atomic>
#include <memory>

namespace coopdyna {

class TrialEngine : public QObject {
    Q_OBJECT
public:
    explicit TrialEngine(QObject* parent = nullptr);
    ~TrialEngine() override; // stops the run and waits for the thread; never terminate()

    EngineState state() const { return state_; }
    // The last E-STOP holds a run (EngineWorker latches it when a run was going or paused).
    bool emergencyStopLatched() const { return latched_; }
    // Tests: the threads that wrote the session's files (the recorder's), and those the checkpoint
    // texts were made on, in order (asked on the engine thread).
    QStringList recordingThreads();
    QStringList checkpointTextThreads();
    // Blocks until the recorder has written everything the engine posted so far (tests).
    void flushRecording();

public slots:
    void setSetup(const coopdyna::TrialSetup& setup);
    void start();
    void pause();
    void step();
    void stop();
    void setTicksPerSecond(double ticksPerSecond);
    // Continues a recorded session from its checkpoint (EngineWorker::resumeSession).
    void resumeSession(const QString& sessionDirectory);
    // The operator's edit of the world during a run (EngineWorker::changeMaze).
    void changeMaze(const coopdyna::MazeChangeRequest& request);
    // Emits emergencyStopRequested() synchronously (a radio facade connected to it sends its stop
    // frames without waiting for the engine), aborts the current batch of ticks and stops the run.
    void emergencyStop();
    // A latched E-STOP's deliberate release: the held run goes on (EngineWorker).
    void releaseEmergencyStop();

signals:
    void emergencyStopRequested();
    void stateChanged(coopdyna::EngineState state);
    void snapshotReady(coopdyna::TeamSnapshotPtr snapshot);
    void legEnded(coopdyna::LegRecord leg);
    void runStarted(int run, QString sessionDirectory);
    void errorOccurred(coopdyna::RunCause cause, QString message);
    void sessionResumed(coopdyna::TrialSetup setup, int run, long tick);
    void mazeChangeRefused(QString why, coopdyna::Maze running);
    void mazeChangeApplied(long tick, QString text);

    // To the worker (queued).
    void setupRequested(coopdyna::TrialSetup setup);
    void startRequested();
    void pauseRequested();
    void stepRequested();
    void stopRequested();
    void speedRequested(double ticksPerSecond);
    void workerEmergencyStopRequested();
    void releaseRequested();
    void resumeRequested(QString sessionDirectory);
    void mazeChangeRequested(coopdyna::MazeChangeRequest request);

private:
    std::shared_ptr<std::atomic<bool>> abort_ = std::make_shared<std::atomic<bool>>(false);
    QThread thread_;
    std::unique_ptr<EngineWorker> worker_;
    EngineState state_ = EngineState::Idle;
    bool latched_ = false;
};

} // namespace coopdyna
