// The grid executor as a run backend: owns the engine thread and its worker (EngineWorker),
// forwards commands queued, and routes E-STOP at once to everything connected to
// `emergencyStopRequested`.
#pragma once

#include "EngineWorker.h"
#include "RunBackend.h"

#include <QObject>
#include <QThread>
#include <atomic>
#include <memory>

namespace coopdyna {

class GridBackend : public RunBackend {
    Q_OBJECT
public:
    explicit GridBackend(QObject* parent = nullptr);
    ~GridBackend() override; // stops the run and waits for the thread; never terminate()

    BackendTraits traits() const override;
    EngineState state() const override { return state_; }
    // The last E-STOP holds a run (EngineWorker latches it when a run was going or paused).
    bool emergencyStopLatched() const override { return latched_; }
    // The trial part of `setup` (setSetup); a grid run has no camera.
    void prepare(const RigSetup& setup) override { setSetup(setup.trial); }
    void setSpeed(double ticksPerSecond) override { setTicksPerSecond(ticksPerSecond); }
    // Tests: the threads that wrote the session's files (the recorder's), and those the checkpoint
    // texts were made on, in order (asked on the engine thread).
    QStringList recordingThreads();
    QStringList checkpointTextThreads();
    // Blocks until the recorder has written everything the engine posted so far (tests).
    void flushRecording();

public slots:
    void setSetup(const coopdyna::TrialSetup& setup);
    void start() override;
    void pause() override;
    void step() override;
    void stop() override;
    void setTicksPerSecond(double ticksPerSecond);
    // Continues a recorded session from its checkpoint (EngineWorker::resumeSession).
    void resumeSession(const QString& sessionDirectory) override;
    // The operator's edit of the world during a run (EngineWorker::changeMaze).
    void changeMaze(const coopdyna::MazeChangeRequest& request) override;
    // Emits emergencyStopRequested() synchronously (a radio facade connected to it sends its stop
    // frames without waiting for the engine), aborts the current batch of ticks and stops the run.
    void emergencyStop() override;
    // A latched E-STOP's deliberate release: the held run goes on (EngineWorker).
    void releaseEmergencyStop() override;

signals:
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
