// The UI thread's handle on the closed-loop rig (paper, sections 3.2-3.4): the in-process simulated
// rig on its own thread (the default), or the hardware rig (camera, tracker, serial radio) by
// options.
#pragma once

#include "TeamSnapshot.h"
#include "TrialSetup.h"
#include "geometry/PlaneHomography.h"
#include "rig/RigConfigFile.h"
#include "rig/RigTrialSupervisor.h"
#include "vision/CameraGroundMap.h"
#include "vision/RobotMarkerConfig.h"

#include <QElapsedTimer>
#include <QImage>
#include <QObject>
#include <QThread>
#include <atomic>
#include <memory>
#include <optional>

class QTimer;

namespace coopdyna {

namespace rig {
class SimulatedRig;
class SimulatedRigLoop;
class LatestPoses;
class RigTrialRunner;
} // namespace rig
namespace radio {
class RadioLink;
}
class SessionRecorder;
class RecorderThread;
struct SessionResume;
class StationCameraPoseSource;
class VideoCaptureSource;
class HardwareTracker;

struct RigEngineSettings {
    bool hardware = false;
    QString camera; // hardware: device number, /dev/video*, file or URL
    QString serial; // hardware: the radio's serial port
    int baud = 1200;
    rig::RobotsConfig robots; // physics (sim) and controller
    RobotMarkerConfig markers = defaultRobotMarkerConfig();
    double timeScale = 1.0;   // sim: rig seconds per wall second
    double trackingRate = 15; // sim: camera frames (and control cycles) per rig second
};

// What the rig runs: the trial's maze and parameters plus the calibration in use (image -> ground).
struct RigSetup {
    TrialSetup trial;
    // raw pixels -> floor (with the lens undistortion when the calibration has intrinsics)
    std::optional<CameraGroundMap> calibration; // sim: nullopt = the simulated camera's own
    QByteArray calibrationJson;                 // written to the session folder when a run starts
};

// Lives on the "rig" thread. The simulated rig is stepped from a 10 ms timer at the time scale;
// while no trial runs, the camera still shows the arena (preview) so that the operator can
// calibrate.
class RigWorker : public QObject {
    Q_OBJECT
public:
    RigWorker(RigEngineSettings settings, std::shared_ptr<std::atomic<bool>> framePending);
    ~RigWorker() override;

    void prepare(const coopdyna::RigSetup& setup); // robots at their homes, camera preview
    void start();
    void pause();
    void stop();
    void emergencyStop();
    void setTimeScale(double timeScale);
    void setCalibration(const coopdyna::CameraGroundMap& imageToGround);
    void shutdown();
    // Continues the rig session recorded in `directory` from its checkpoint (docs/rig.md,
    // "Resuming a rig session"): every robot placed at the centre of its checkpoint cell, legs.csv
    // appended to. A bad folder or a grid session: errorOccurred("resume", ...) naming the file.
    void resumeSession(const QString& directory);
    // Fault drills (tests, docs): the camera delivers nothing / the radio goes silent.
    void setCameraGone(bool gone);
    void setLinkCut(bool cut);
    // Robot `robot` is found in one of every `keepOneIn` camera frames (StationCameraPoseSource).
    void setTrackingDropout(int robot, int keepOneIn);

signals:
    void stateChanged(coopdyna::EngineState state);
    void snapshotReady(coopdyna::TeamSnapshotPtr snapshot);
    void frameReady(const QImage& frame);
    void legEnded(coopdyna::LegRecord leg);
    void runStarted(int run, QString sessionDirectory);
    void sessionResumed(coopdyna::TrialSetup setup, int run, long tick);
    void errorOccurred(QString cause, QString message);
    void causeCleared(QString cause);

private:
    void tick();
    void ensureTimer();
    // `resume`: the supervisor restored from its checkpoint, the robots in their checkpoint cells.
    bool buildRig(bool forRun, const SessionResume* resume = nullptr);
    // <session>/checkpoint.txt when no drive is active; `force` skips the once-a-second limit.
    void checkpoint(bool force);
    void setState(EngineState state);
    void publish(bool force);
    void onPauseCause(rig::PauseCause cause);
    void record(const QString& event);
    void reportOnce(const QString& cause, const QString& message);

    RigEngineSettings settings_;
    std::shared_ptr<std::atomic<bool>> framePending_;
    std::optional<RigSetup> setup_;
    std::unique_ptr<rig::RigTrialSupervisor> supervisor_;
    std::unique_ptr<rig::SimulatedRig> rig_;
    StationCameraPoseSource* camera_ = nullptr; // owned by rig_
    std::unique_ptr<rig::SimulatedRigLoop> loop_;
    std::unique_ptr<QTimer> timer_;
    std::unique_ptr<SessionRecorder> recorder_;
    QString recorderDirectory_;
    bool checkpointDue_ = false; // a leg ended since the last checkpoint
    QElapsedTimer checkpointClock_;
    EngineState state_ = EngineState::Idle;
    int run_ = 0;
    bool cameraGone_ = false;
    bool linkCut_ = false;
    QElapsedTimer wall_;
    qint64 lastTickMs_ = 0;
    qint64 lastPublishMs_ = -1000;
    qint64 lastPreviewMs_ = -1000;
    long framesPublished_ = 0;
    long lastFrameIndex_ = -1;
    std::vector<std::optional<GroundPose>> lastSeen_;
    // Rates over the last publish window.
    QElapsedTimer window_;
    long windowFrames_ = 0;
    long windowTicks0_ = 0;
    long windowControls0_ = 0;
    std::vector<long> windowTracked0_;
    std::vector<double> posesPerSecond_;        // per robot, over the last window
    std::vector<std::pair<int, int>> dropouts_; // drills: (robot, keepOneIn)
    double cameraFps_ = 0, controlRate_ = 0, decisionsPerSecond_ = 0;
    QStringList reported_;
};

// The facade the main window holds. Commands are queued to the rig thread; E-STOP also goes
// straight to the radio (hardware) from the UI thread. Hardware runs reuse rig::RigTrialRunner.
class RigEngine : public QObject {
    Q_OBJECT
public:
    explicit RigEngine(RigEngineSettings settings, QObject* parent = nullptr);
    ~RigEngine() override; // stops the robots and waits for the threads; never terminate()

    const RigEngineSettings& settings() const { return settings_; }
    bool hardware() const { return settings_.hardware; }
    EngineState state() const { return state_; }

    void prepare(const RigSetup& setup);
    void start();
    void pause();
    void stop();
    void emergencyStop();
    void setTimeScale(double timeScale);
    void setCalibration(const CameraGroundMap& imageToGround);
    void setCameraGone(bool gone);
    void setLinkCut(bool cut);
    void setTrackingDropout(int robot, int keepOneIn); // simulated rig only (drill)
    // Continues a recorded rig session from its checkpoint (simulated: on the rig thread; hardware:
    // no robot drives until every one is in its checkpoint cell). sessionResumed, or an error.
    void resumeSession(const QString& directory);
    // Hardware: blocks until the recorder has written everything posted so far (tests, shutdown).
    void flushRecording();

signals:
    void emergencyStopRequested(); // synchronous, on the UI thread
    void stateChanged(coopdyna::EngineState state);
    void snapshotReady(coopdyna::TeamSnapshotPtr snapshot);
    void frameReady(const QImage& frame);
    void legEnded(coopdyna::LegRecord leg);
    void runStarted(int run, QString sessionDirectory);
    void sessionResumed(coopdyna::TrialSetup setup, int run, long tick);
    void errorOccurred(QString cause, QString message);
    void causeCleared(QString cause);

private:
    void startHardware(const SessionResume* resume = nullptr);
    void stopHardware();
    void setState(EngineState state);
    void reportOnce(const QString& cause, const QString& message);
    void record(const QString& event); // hardware: an events.log line, on the recorder's thread

    RigEngineSettings settings_;
    EngineState state_ = EngineState::Idle;
    std::shared_ptr<std::atomic<bool>> framePending_ = std::make_shared<std::atomic<bool>>(false);
    // Simulated rig.
    QThread thread_;
    RigWorker* worker_ = nullptr; // deleted on its thread when the thread finishes
    // Hardware rig.
    std::optional<RigSetup> setup_;
    std::unique_ptr<rig::LatestPoses> poses_;
    std::unique_ptr<VideoCaptureSource> capture_;
    QThread trackingThread_;
    HardwareTracker* tracker_ = nullptr; // deleted on its thread
    std::unique_ptr<radio::RadioLink> link_;
    std::unique_ptr<rig::RigTrialRunner> runner_;
    std::unique_ptr<RecorderThread> recorder_; // hardware: writes on its own thread
    // Set on this thread when a leg ended; the engine thread's cycle then checkpoints between
    // steps.
    std::shared_ptr<std::atomic<bool>> checkpointDue_ = std::make_shared<std::atomic<bool>>(false);
    // The context of the queued checkpoint saves: deleted with the runner, so that a checkpoint
    // still queued goes with the leg rows queued before it (a checkpoint never counts a row not
    // written).
    std::unique_ptr<QObject> checkpointSink_;
    int run_ = 0;
    QStringList reported_;
    double cameraFps_ = 0;         // hardware: as the capture worker measures it
    double trackingMs_ = 0;        // hardware: the tracker's time for the newest frame
    QList<double> posesPerSecond_; // hardware: per robot, as the tracker counts them
    bool cameraDown_ = false;      // hardware: the capture lost its stream and no frame came since
    QString cameraMessage_;        // hardware: why the camera is down (the capture's words)
    QString radioMessage_;         // hardware: why the radio is down (the port's words)
    QElapsedTimer lastFrameClock_; // hardware: since the tracker's last frame reached the UI
    QElapsedTimer framesAgain_;    // hardware: since the first frame after the camera went down
};

} // namespace coopdyna

Q_DECLARE_METATYPE(coopdyna::RigSetup)
