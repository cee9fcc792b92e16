// The station's simulated rig: the in-process robots, camera and supervisor stepped on the "rig"
// thread, with its own recording, checkpoints and resume.
#pragma once

#include "RigSetup.h"
#include "TeamSnapshot.h"
#include "rig/RigTrialSupervisor.h"

#include <QElapsedTimer>
#include <QImage>
#include <QObject>
#include <QStringList>
#include <atomic>
#include <memory>
#include <optional>
#include <vector>

class QTimer;

namespace coopdyna {

namespace rig {
class SimulatedRig;
class SimulatedRigLoop;
} // namespace rig
class SessionRecorder;
struct SessionResume;
class StationCameraPoseSource;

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

} // namespace coopdyna
