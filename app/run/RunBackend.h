// What every kind of run implements for the RunSession (docs/architecture.md, "The run layer"):
// the grid executor, the rig (simulated or hardware), and the next ones (a replay, firmware in an
// emulator, agents in other processes) as new classes. Control comes from the session's thread and
// returns at once; every effect comes back as a signal.
#pragma once

#include "RigSetup.h"
#include "RunCauseText.h"
#include "RunState.h"
#include "TeamSnapshot.h"
#include "TrialSetup.h"
#include "files/SessionRecorder.h"

#include <QImage>
#include <QObject>
#include <QString>
#include <QStringList>
#include <limits>

namespace coopdyna {

// What a backend can do and how it counts: the window offers a control only where it applies and
// words its messages from these, never from the backend's type.
struct BackendTraits {
    QString title; // "grid executor", "simulated rig", "hardware rig"
    QString
        devices; // what it drives, for the status bar ("camera 0, radio /dev/ttyUSB0"), or empty
    SessionKind sessionKind = SessionKind::Grid; // the session folders it records and resumes
    // The unit a run's progress and a maze change are counted in: "tick" or "decision".
    QString pointName = QStringLiteral("tick");
    // The speed control: ticks per wall second (Step too), a time scale of its clock, or none
    // (real robots run in real time).
    enum class Speed { TicksPerSecond, TimeScale, RealTime };
    Speed speed = Speed::TicksPerSecond;
    bool steps = false;           // Step: one tick while paused or idle
    bool camera = false;          // frames (and a calibration to go with them)
    bool simulatedCamera = false; // the camera frames the maze it is given (its own calibration)
    bool acceptsTrackedCells = false; // recovery in place: agents go on from the tracked cells
    bool planningAuto = false;        // `--planning auto` applies (K set by the control period)
    int maxRobots = std::numeric_limits<int>::max(); // the robots it can run (a rig: its markers)
};

class RunBackend : public QObject {
    Q_OBJECT
public:
    using QObject::QObject;
    ~RunBackend() override = default;

    virtual BackendTraits traits() const = 0;
    virtual EngineState state() const = 0;
    // The last E-STOP holds a run (Start refused; releaseEmergencyStop continues it, stop ends it).
    virtual bool emergencyStopLatched() const = 0;
    // A run is going, paused, or held by a latched E-STOP.
    bool runGoing() const {
        const EngineState s = state();
        return s == EngineState::Running || s == EngineState::Paused || emergencyStopLatched();
    }

    // The next run's maze, settings and calibration (start() begins it).
    virtual void prepare(const RigSetup& setup) = 0;
    // What the backend shows before a run (a camera backend: the arena with the robots at the
    // maze's homes); nothing while a run goes. Default: nothing to show.
    virtual void preview(const RigSetup& setup) { Q_UNUSED(setup); }
    // Starts the prepared run, or continues a paused one.
    virtual void start() = 0;
    virtual void pause() = 0;
    // One tick (traits().steps); default: nothing.
    virtual void step() {}
    virtual void stop() = 0;
    // Latches while a run goes; robots stopped at once (emergencyStopRequested, synchronous).
    virtual void emergencyStop() = 0;
    virtual void releaseEmergencyStop() = 0;
    // Ticks per second or the clock's time scale (traits().speed); <= 0: as fast as possible.
    virtual void setSpeed(double speed) = 0;
    // Continues the run recorded in `directory` (a folder of traits().sessionKind).
    virtual void resumeSession(const QString& directory) = 0;
    // The operator's edit of the world during a run (issue 29).
    virtual void changeMaze(const MazeChangeRequest& request) = 0;
    // Recovery in place (traits().acceptsTrackedCells); default: refused.
    virtual void acceptTrackedCells();
    // The camera's image -> ground map (traits().camera); default: nothing to calibrate.
    virtual void setCalibration(const CameraGroundMap& imageToGround) { Q_UNUSED(imageToGround); }

signals:
    void emergencyStopRequested(); // synchronous, on the session's thread (a radio's stop frames)
    void stateChanged(coopdyna::EngineState state);
    void snapshotReady(coopdyna::TeamSnapshotPtr snapshot);
    void frameReady(const QImage& frame);
    void legEnded(coopdyna::LegRecord leg);
    void runStarted(int run, QString sessionDirectory);
    // A session was resumed: its maze and settings (the folder in `setup`), the run and the point
    // (tick or decision) it goes on from.
    void sessionResumed(coopdyna::TrialSetup setup, int run, long point);
    // `cause` groups repeats so the UI reports each cause once.
    void errorOccurred(coopdyna::RunCause cause, QString message);
    void causeCleared(coopdyna::RunCause cause);
    // The edit did not take effect (why); `running` is the world the run goes on in.
    void mazeChangeRefused(QString why, coopdyna::Maze running);
    // An edit took effect at `point` (tick or decision; `text`: its cells, for the operator).
    void mazeChangeApplied(long point, QString text);
    // Recovery in place: the agents go on from the tracked cells (`moved`: who moved where).
    void placementAccepted(QStringList moved);
};

} // namespace coopdyna
