// The station's simulated rig behind rig::Rig: in-process robots, a simulated 1200 bps link and the
// simulated camera with its tracker, stepped on the rig's own "rig" thread at a time scale.
#pragma once

#include "rig/Rig.h"
#include "rig/RigConfigFile.h"
#include "vision/RobotMarkerConfig.h"

#include <QThread>
#include <atomic>
#include <memory>

namespace coopdyna {

class SimulatedStationWorker;

struct SimulatedStationRigSettings {
    rig::RobotsConfig robots; // physics and controller
    RobotMarkerConfig markers = defaultRobotMarkerConfig();
    int baud = 1200;
    double timeScale = 1.0;   // rig seconds per wall second
    double trackingRate = 15; // camera frames (and control cycles) per rig second
};

// Threads: "rig" (robots, link, camera, tracker and the trial's supervisor, from a 10 ms timer).
// The owner's thread only receives the rig's signals and a copy of the newest frame. While no trial
// decides, the camera still shows the arena (the preview) so that the operator can calibrate, and
// the robots of a stopped trial coast to rest.
class SimulatedStationRig : public rig::Rig {
    Q_OBJECT
public:
    explicit SimulatedStationRig(SimulatedStationRigSettings settings, QObject* parent = nullptr);
    ~SimulatedStationRig() override; // stops the robots and ends the thread; never terminate()

    // Robots at the centres of the cells `supervisor` has them in, the camera showing them; the
    // supervisor only shows (no decisions), `observer.onCycle` sees it at every preview frame.
    // Returns what is wrong, or empty.
    QString show(std::unique_ptr<rig::RigTrialSupervisor> supervisor,
                 const CameraGroundMap& calibration, rig::RigTrialRunnerSettings observer) override;

    QString startTrial(std::unique_ptr<rig::RigTrialSupervisor> supervisor,
                       const CameraGroundMap& calibration,
                       rig::RigTrialRunnerSettings runner = {}) override;
    void stopTrial(std::function<void(const rig::RigTrialSupervisor&)> last = {}) override;
    bool trialRunning() const override { return trialRunning_; }
    void waitForStop() override; // the rig thread has served everything queued before
    void setEmergencyStop(bool engaged) override;
    void withSupervisor(std::function<void(rig::RigTrialSupervisor&)> f) override;
    bool stopsAtStepEnd() const override { return true; }
    void setCalibration(const CameraGroundMap& calibration) override;
    void displayFrameTaken() override { displayPending_->store(false); }
    bool linkUp() const override { return !linkCut_->load(); }
    QString describe() const override;
    bool canPause() const override { return true; }
    void setPaused(bool paused,
                   std::function<void(const rig::RigTrialSupervisor&)> then = {}) override;
    bool placesRobots() const override { return true; }
    std::optional<CameraGroundMap> ownCalibration(const Maze& maze) const override;
    void setTimeScale(double timeScale) override;

    // Fault drills (tests, docs): the camera delivers nothing / the radio goes silent / robot
    // `robot` (1-based) is found in one of every `keepOneIn` frames.
    void setCameraGone(bool gone);
    void setLinkCut(bool cut);
    void setTrackingDropout(int robot, int keepOneIn);

private:
    QString install(std::unique_ptr<rig::RigTrialSupervisor> supervisor,
                    const CameraGroundMap& calibration, rig::RigTrialRunnerSettings observer,
                    bool decide);
    template <typename F> void toWorker(F f);

    SimulatedStationRigSettings settings_;
    double timeScale_;
    bool trialRunning_ = false;
    std::shared_ptr<std::atomic<bool>> displayPending_ = std::make_shared<std::atomic<bool>>(false);
    std::shared_ptr<std::atomic<bool>> linkCut_ = std::make_shared<std::atomic<bool>>(false);
    QThread thread_;
    SimulatedStationWorker* worker_; // deleted on its thread when the thread finishes
};

} // namespace coopdyna
