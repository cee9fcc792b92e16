// The UI thread's handle on the closed-loop rig (paper, sections 3.2-3.4): the in-process simulated
// rig on its own thread (the default), or the hardware rig (camera, tracker, serial radio) by
// options. A thin facade: the simulated rig is SimulatedRigWorker, the hardware rig
// HardwareRigSession around rig::HardwareRig.
#pragma once

#include "RigSetup.h"
#include "TeamSnapshot.h"

#include <QImage>
#include <QObject>
#include <QThread>
#include <atomic>
#include <memory>

namespace coopdyna {

namespace rig {
class HardwareRig;
}
class RigWorker;
class HardwareRigSession;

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
    // Returns at once on either rig (hardware: the runner and the radio link end on the rig's
    // teardown thread).
    void stop();
    void emergencyStop();
    void setTimeScale(double timeScale);
    void setCalibration(const CameraGroundMap& imageToGround);
    void setCameraGone(bool gone);                     // simulated rig only (drill)
    void setLinkCut(bool cut);                         // simulated rig only (drill)
    void setTrackingDropout(int robot, int keepOneIn); // simulated rig only (drill)
    // Continues a recorded rig session from its checkpoint (simulated: on the rig thread; hardware:
    // no robot drives until every one is in its checkpoint cell). sessionResumed, or an error.
    void resumeSession(const QString& directory);
    // Hardware: blocks until the recorder has written everything posted so far (tests, shutdown).
    void flushRecording();
    // The hardware rig's devices (tests, benchmarks), or nullptr on the simulated rig.
    rig::HardwareRig* hardwareRig() const;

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
    void setState(EngineState state);
    template <typename F> void toWorker(F f);

    RigEngineSettings settings_;
    EngineState state_ = EngineState::Idle;
    // Simulated rig (only when not hardware).
    std::shared_ptr<std::atomic<bool>> framePending_ = std::make_shared<std::atomic<bool>>(false);
    QThread thread_;
    RigWorker* worker_ = nullptr; // deleted on its thread when the thread finishes
    // Hardware rig.
    std::unique_ptr<HardwareRigSession> hardware_;
};

} // namespace coopdyna
