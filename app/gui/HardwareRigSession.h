// The station's hardware rig session: rig::HardwareRig (camera, tracking, supervisor, radio on
// their own threads) plus what the window adds on the UI thread: snapshots, the camera-outage
// notices, the session recording (on its own thread) and resume.
#pragma once

#include "RigSetup.h"
#include "TeamSnapshot.h"
#include "rig/HardwareRig.h"

#include <QElapsedTimer>
#include <QImage>
#include <QList>
#include <QObject>
#include <QStringList>
#include <atomic>
#include <memory>
#include <optional>

namespace coopdyna {

class RecorderThread;
struct SessionResume;

class HardwareRigSession : public QObject {
    Q_OBJECT
public:
    // The camera starts at once (the operator sees it, and can calibrate, before a trial).
    explicit HardwareRigSession(RigEngineSettings settings, QObject* parent = nullptr);
    // Ends the trial (the robots get stop), then the rig's threads and the recorder's.
    ~HardwareRigSession() override;

    EngineState state() const { return state_; }
    void prepare(const RigSetup& setup) { setup_ = setup; }
    void start();
    // A real robot cannot be frozen mid-drive: pausing the hardware rig stops the run.
    void pause();
    // Returns at once: the runner and the radio link end on the rig's teardown thread.
    void stop();
    void emergencyStop();
    void setCalibration(const CameraGroundMap& imageToGround);
    // No robot drives until every one stands in its checkpoint cell (docs/rig.md).
    void resumeSession(const QString& directory);
    // Blocks until the recorder has written everything posted so far (tests, shutdown).
    void flushRecording();
    rig::HardwareRig& rig() { return *hardware_; }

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
    void startTrial(const SessionResume* resume);
    void stopTrial();
    void setState(EngineState state);
    void reportOnce(const QString& cause, const QString& message);
    void record(const QString& event); // an events.log line, on the recorder's thread
    void onFrame(const VideoFrame& frame, double trackingMs);
    void onPause(rig::PauseCause cause);
    void publish(const std::shared_ptr<TeamSnapshot>& snap, long trial);

    RigEngineSettings settings_;
    std::unique_ptr<rig::HardwareRig> hardware_;
    EngineState state_ = EngineState::Idle;
    std::optional<RigSetup> setup_;
    std::unique_ptr<RecorderThread> recorder_;
    // Set on this thread when a leg ended; the engine thread's cycle then checkpoints between
    // steps.
    std::shared_ptr<std::atomic<bool>> checkpointDue_ = std::make_shared<std::atomic<bool>>(false);
    // Which trial this is: what the engine thread queued for an earlier (stopped) trial is dropped
    // (a checkpoint still queued goes with the leg rows queued before it).
    long trial_ = 0;
    bool trialActive_ = false;
    int run_ = 0;
    QStringList reported_;
    double cameraFps_ = 0;         // as the capture worker measures it
    double trackingMs_ = 0;        // the tracker's time for the newest frame
    QList<double> posesPerSecond_; // per robot, as the tracker counts them
    bool cameraDown_ = false;      // the capture lost its stream and no frame came since
    QString cameraMessage_;        // why the camera is down (the capture's words)
    QString radioMessage_;         // why the radio is down (the port's words)
    QElapsedTimer lastFrameClock_; // since the tracker's last frame reached the UI
    QElapsedTimer framesAgain_;    // since the first frame after the camera went down
};

} // namespace coopdyna
