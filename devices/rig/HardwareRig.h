// The hardware rig as one composition: capture -> tracking thread -> latest poses -> trial
// supervisor (engine thread) -> radio link (radio thread); it owns every one of its threads.
#pragma once

#include "rig/Rig.h"
#include "vision/RobotMarkerConfig.h"

#include <QThread>
#include <atomic>
#include <memory>
#include <vector>

namespace coopdyna {
class VideoCaptureSource;
}
namespace coopdyna::radio {
class RadioLink;
}

namespace coopdyna::rig {

class LatestPoses;
class RigTracker;
struct HardwareTrialParts;

struct HardwareRigSettings {
    QString camera; // device number, /dev/video*, file or URL
    QString serial; // the radio's serial port
    int baud = 1200;
    RobotMarkerConfig markers = defaultRobotMarkerConfig();
    double staleAfter = 0.5;   // a pose older than this (wall s) is lost: the trial pauses
    double controlRate = 20.0; // control cycles per wall second
    // The display copy (displayFrame): at most this many per second, and only when the owner has
    // taken the previous one (displayFrameTaken); 0 = no display copies (the CLI).
    double displayFps = 30.0;
};

// Threads: "capture" (the VideoCaptureSource's reader), "tracking" (the capture's frames are
// delivered here, not to the owner's thread: MarkerTracker -> LatestPoses), "engine" (the
// RigTrialRunner's supervisor, a control cycle at controlRate), "radio" (the paced serial worker),
// and "teardown" (stopTrial() ends the runner and the link there). The owner's thread (the UI)
// only receives signals and a copy of the newest frame; nothing the robots wait for runs on it.
class HardwareRig : public Rig {
    Q_OBJECT
public:
    // Starts the camera at once (the operator sees it, and can calibrate, before a trial).
    explicit HardwareRig(HardwareRigSettings settings, QObject* parent = nullptr);
    // Ends the trial (robots get stop), waits for the teardown, stops the camera and the threads.
    ~HardwareRig() override;

    const HardwareRigSettings& settings() const { return settings_; }

    // A trial of `supervisor` with poses through `calibration` (raw pixels -> floor); the radio
    // link opens now. Returns what is wrong (fewer markers than robots, a bad tracker setup) or
    // empty. A trial still running is stopped first. Waits (bounded: one radio stop round + 100 ms)
    // only for the previous trial's teardown if one is still going, never for the robots.
    QString startTrial(std::unique_ptr<RigTrialSupervisor> supervisor,
                       const CameraGroundMap& calibration,
                       RigTrialRunnerSettings runner = {}) override;
    // Never waits: the trial's signals stop at once, but for the legs that ended before `last`
    // (they arrive, ahead of what `last` posts); every robot gets stop on the engine thread,
    // which then runs `last`; the runner and the link (a round of stop frames, then the port
    // closes) are ended on the teardown thread.
    void stopTrial(std::function<void(const RigTrialSupervisor&)> last = {}) override;
    bool trialRunning() const override { return runner_ != nullptr; }
    void waitForStop() override { waitForTeardown(); }
    // Straight to the radio thread (stop frames within one radio frame) and to the supervisor;
    // queued, never waits.
    void setEmergencyStop(bool engaged) override;
    void withSupervisor(std::function<void(RigTrialSupervisor&)> f) override;
    // A real robot cannot be frozen mid-drive, but it can be held (issue 27): paused, every robot
    // gets stop where it stands and the trial waits (the camera and the radio go on); resumed,
    // each drive goes on to its cell. `then` as stopTrial's `last`, on the engine thread.
    bool canPause() const override { return true; }
    bool stopsAtStepEnd() const override { return true; }
    void setPaused(bool paused, std::function<void(const RigTrialSupervisor&)> then = {}) override;
    void setCalibration(const CameraGroundMap& calibration) override;
    void displayFrameTaken() override;
    bool linkUp() const override;
    QString describe() const override;

    // The running trial's link (tests, benchmarks: E-STOP timing, latency samples), or nullptr.
    radio::RadioLink* link() const { return link_.get(); }
    // The running trial's poses (tests: a stand-in for the camera publishes into them), or null.
    std::shared_ptr<LatestPoses> trialPoses() const { return poses_; }
    // Latencies (ms) from a frame's capture to the first radio frame written with commands
    // computed from it, since the last call (the running trial's link; empty without one).
    std::vector<double> takeLatencySamples();
    // Camera frames tracked into a trial's poses since the rig started (any thread).
    long framesTracked() const { return framesTracked_->load(); }
    // True while a stopped trial's runner and link are still being ended (tests).
    bool tearingDown() const;
    // Blocks until the last stopTrial()'s teardown has finished (tests, shutdown).
    void waitForTeardown();

private:
    HardwareRigSettings settings_;
    QThread trackingThread_;
    RigTracker* tracker_ = nullptr;         // lives on trackingThread_
    VideoCaptureSource* capture_ = nullptr; // lives on trackingThread_
    std::shared_ptr<LatestPoses> poses_;
    std::unique_ptr<radio::RadioLink> link_;
    // The running trial's link for linkUp() on the engine thread (it outlives every cycle: the
    // teardown ends the runner first).
    std::atomic<radio::RadioLink*> liveLink_{nullptr};
    std::unique_ptr<RigTrialRunner> runner_;
    std::unique_ptr<QThread> teardown_;
    std::shared_ptr<std::atomic<bool>> displayPending_ = std::make_shared<std::atomic<bool>>(false);
    std::shared_ptr<std::atomic<long>> framesTracked_ = std::make_shared<std::atomic<long>>(0);
};

} // namespace coopdyna::rig
