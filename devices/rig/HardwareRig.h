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
class MarkerTracker;
class VideoCaptureSource;
} // namespace coopdyna
namespace coopdyna::radio {
class RadioLink;
}

namespace coopdyna::rig {

class LatestPoses;
class RigTracker;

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
// RigTrialRunner's supervisor, a control cycle at controlRate; before Start the shown trial's, a
// few cycles a second that only look), "radio" (the paced serial worker), and "teardown" (a
// stopped or replaced runner, and a link of another number of robots, end there). The owner's
// thread (the UI) only receives signals and a copy of the newest frame; nothing the robots wait
// for runs on it.
//
// The devices stand from the first show() or startTrial() (issue 27: before, the poses and the
// link were made at Start and ended at Stop, so nothing was tracked or linked before a run): the
// poses the tracker publishes into and the radio link (the port open) are kept across shows and
// trials while the number of robots stays, so a trial takes them over and the port is opened once.
class HardwareRig : public Rig {
    Q_OBJECT
public:
    // Starts the camera at once (the operator sees it, and can calibrate, before a trial).
    explicit HardwareRig(HardwareRigSettings settings, QObject* parent = nullptr);
    // Ends the trial (robots get stop), waits for the teardown, ends the link (a round of stop
    // frames, the port closed), stops the camera and the threads.
    ~HardwareRig() override;

    const HardwareRigSettings& settings() const { return settings_; }

    // A trial of `supervisor` with poses through `calibration`, on the rig's poses and link (made
    // now if none stand for this number of robots). Returns what is wrong (fewer markers than
    // robots, a bad tracker setup) or empty. A trial still running is stopped first. Waits
    // (bounded: one radio stop round + 100 ms) only when the link of another number of robots must
    // close before the port opens again, or for a teardown still going, never for the robots.
    QString startTrial(std::unique_ptr<RigTrialSupervisor> supervisor,
                       const CameraGroundMap& calibration,
                       RigTrialRunnerSettings runner = {}) override;
    // Before Start: tracks the robots of `supervisor` through `calibration` and opens the link
    // (radioConnected or radioError); `observer.onCycle` sees the supervisor on the engine thread
    // with the poses tracked now and every robot at stop, at most 15 times a second. Nothing is
    // decided or sent but the link's stop frames. Refused while a trial runs. Waits as startTrial.
    QString show(std::unique_ptr<RigTrialSupervisor> supervisor, const CameraGroundMap& calibration,
                 RigTrialRunnerSettings observer) override;
    // Never waits: the trial's signals stop at once, but for the legs that ended before `last`
    // (they arrive, ahead of what `last` posts); every robot gets stop on the engine thread,
    // which then runs `last`; the runner is ended on the teardown thread. The tracking and the
    // link go on (the robots are still shown and reached after the trial).
    void stopTrial(std::function<void(const RigTrialSupervisor&)> last = {}) override;
    bool trialRunning() const override { return trial_ && !finished_; }
    void waitForStop() override { waitForTeardown(); }
    // Straight to the radio thread (stop frames within one radio frame) and to the supervisor;
    // queued, never waits. Before any link, kept for the link when it opens.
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

    // The rig's link (tests, benchmarks: E-STOP timing, latency samples), or nullptr before the
    // first show or trial.
    radio::RadioLink* link() const { return link_.get(); }
    // The rig's poses (tests: a stand-in for the camera publishes into them), or nullptr before
    // the first show or trial.
    std::shared_ptr<LatestPoses> trialPoses() const { return poses_; }
    // Latencies (ms) from a frame's capture to the first radio frame written with commands
    // computed from it, since the last call (the rig's link; empty without one).
    std::vector<double> takeLatencySamples();
    // Camera frames tracked into the rig's poses since the rig started (any thread).
    long framesTracked() const { return framesTracked_->load(); }
    // True while a stopped or replaced runner (or link) is still being ended (tests).
    bool tearingDown() const;
    // Blocks until the last teardown has finished (tests, shutdown).
    void waitForTeardown();

private:
    // The tracker of `robots` robots through `calibration`, or what is wrong with it.
    QString trackerFor(int robots, const CameraGroundMap& calibration,
                       std::shared_ptr<MarkerTracker>& tracker, RobotMarkerConfig& used) const;
    // Replaces the runner by one of `supervisor` (a trial's when `trial`, else a show's) on the
    // poses and link of `robots` robots, the tracker now `tracker`.
    void install(std::unique_ptr<RigTrialSupervisor> supervisor, int robots,
                 std::shared_ptr<MarkerTracker> tracker, RobotMarkerConfig used,
                 RigTrialRunnerSettings runner, bool trial);
    // Hands the runner (and with `devices` the link and the poses) to the teardown thread, once
    // the previous teardown has ended.
    void retire(bool devices);

    HardwareRigSettings settings_;
    QThread trackingThread_;
    RigTracker* tracker_ = nullptr;         // lives on trackingThread_
    VideoCaptureSource* capture_ = nullptr; // lives on trackingThread_
    std::shared_ptr<LatestPoses> poses_;
    int robots_ = 0; // poses_ and link_ are for this many robots
    std::unique_ptr<radio::RadioLink> link_;
    // The rig's link for linkUp() on the engine thread (it outlives every cycle: a runner ends
    // before its link).
    std::atomic<radio::RadioLink*> liveLink_{nullptr};
    std::unique_ptr<RigTrialRunner> runner_; // the trial's, or the shown one's
    bool trial_ = false;                     // runner_ is a trial's (until stopTrial)
    bool finished_ = false;                  // and that trial has finished
    bool emergencyStop_ = false;
    std::unique_ptr<QThread> teardown_;
    std::shared_ptr<std::atomic<bool>> displayPending_ = std::make_shared<std::atomic<bool>>(false);
    std::shared_ptr<std::atomic<long>> framesTracked_ = std::make_shared<std::atomic<long>>(0);
};

} // namespace coopdyna::rig
