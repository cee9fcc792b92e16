// The one run session the station's window holds (docs/architecture.md, "The run layer"): its
// backends (the grid executor and the rig, each a RunBackend), which of them runs, and the run's
// lifecycle for all of them alike: prepare, start, pause, step, stop, E-STOP and its release,
// resume of a recorded session (by the kind of run that recorded it), maze changes, recovery in
// place. The window never names a backend's type: it asks the traits.
#pragma once

#include "RigBackend.h"
#include "RunBackend.h"

#include <QObject>
#include <memory>
#include <vector>

namespace coopdyna {

class RunSession : public QObject {
    Q_OBJECT
public:
    explicit RunSession(QObject* parent = nullptr);
    ~RunSession() override; // each backend stops its run and waits for its threads

    // The station's backends, in the order of TrialControlsPanel::Runner: the rig (simulated, or
    // hardware by `rig.hardware`), then the grid executor.
    static std::unique_ptr<RunSession> forStation(const RigBackendSettings& rig,
                                                  QObject* parent = nullptr);

    // Takes `backend` (the session owns it); returns its index.
    int add(std::unique_ptr<RunBackend> backend);
    int backendCount() const { return static_cast<int>(backends_.size()); }
    RunBackend& backend(int index) const { return *backends_.at(static_cast<std::size_t>(index)); }
    // The backend that runs (0 until select): its state, snapshots, legs and speed.
    RunBackend& current() const { return backend(current_); }
    int currentIndex() const { return current_; }
    BackendTraits traits() const { return current().traits(); }
    // Makes `index` the backend that runs; stateChanged then says its state.
    void select(int index);
    // The first backend with a camera (frames, calibration), or nullptr.
    RunBackend* camera() const;

    EngineState state() const { return current().state(); }
    bool emergencyStopLatched() const { return current().emergencyStopLatched(); }
    // Some backend's run is going, paused or held (a resume or a calibration waits for it).
    bool anyRunGoing() const;

    // The current backend's.
    void prepare(const RigSetup& setup) { current().prepare(setup); }
    void start() { current().start(); }
    void pause() { current().pause(); }
    void step() { current().step(); }
    void stop() { current().stop(); }
    void releaseEmergencyStop() { current().releaseEmergencyStop(); }
    void setSpeed(double speed) { current().setSpeed(speed); }
    void changeMaze(const MazeChangeRequest& request) { current().changeMaze(request); }
    void acceptTrackedCells() { current().acceptTrackedCells(); }
    // Every backend: the robots stop at once, whichever runs.
    void emergencyStop();
    // Every backend's: what each shows before a run, and the camera's calibration.
    void preview(const RigSetup& setup);
    void setCalibration(const CameraGroundMap& imageToGround);
    // Every backend stops its run (quitting).
    void stopAll();
    // The backend that records sessions of `directory`'s kind resumes it (and runs from then on);
    // a folder of no known kind goes to the first backend, which names the problem.
    void resumeSession(const QString& directory);

signals:
    // The current backend's (the others' are dropped, as their runs are not shown).
    void stateChanged(coopdyna::EngineState state);
    void snapshotReady(coopdyna::TeamSnapshotPtr snapshot);
    void legEnded(coopdyna::LegRecord leg);
    // Every backend's.
    void emergencyStopRequested();
    void errorOccurred(coopdyna::RunCause cause, QString message);
    void causeCleared(coopdyna::RunCause cause);
    void runStarted(int run, QString sessionDirectory);
    // `backend` recorded the session and runs now (select was called).
    void sessionResumed(coopdyna::TrialSetup setup, int run, long point, int backend);
    void mazeChangeRefused(QString why, coopdyna::Maze running);
    void mazeChangeApplied(long point, QString text, QString pointName);
    void placementAccepted(QStringList moved);
    // The camera's frames; `shown`: its backend is the one that runs.
    void frameReady(const QImage& frame, bool shown);

private:
    std::vector<std::unique_ptr<RunBackend>> backends_;
    int current_ = 0;
};

} // namespace coopdyna
