// The in-process simulated rig: simulated robots, a simulated 1200 bps link and a pose source.
#pragma once

#include "control/DriveCommand.h"
#include "radio/RadioCommandScheduler.h"
#include "rig/PoseSource.h"
#include "simulation/SimulatedArena.h"
#include "simulation/SimulatedRadioLink.h"

#include <functional>
#include <memory>

namespace coopdyna::rig {

struct SimulatedRigSettings {
    sim::RobotPhysics physics;
    int baud = 1200;
    double bitErrorRate = 0.0;
    double physicsStep = 0.002; // s
    double trackingRate = 20.0; // pose updates (and control cycles) per second
    double poseNoise = 0.002;   // std. deviation of the tracked position, m
    double headingNoise = 0.01; // rad
    std::uint64_t seed = 1;
};

std::optional<std::string> validate(const SimulatedRigSettings& s);

// Ground-truth poses of the simulated robots plus seeded Gaussian noise (the stand-in for the
// simulated camera and colour tracker of the vision issue).
class GroundTruthPoseSource final : public PoseSource {
public:
    GroundTruthPoseSource(const sim::SimulatedArena& arena, double positionNoise,
                          double headingNoise, std::uint64_t seed);
    std::vector<std::optional<GroundPose>> poses(double now) override;
    // Tests: robot r disappears from the view while hidden.
    void setHidden(int robot, bool hidden);

private:
    const sim::SimulatedArena& arena_;
    double positionNoise_;
    double headingNoise_;
    Random rng_;
    std::vector<bool> hidden_;
};

class SimulatedRig {
public:
    // Robots start at the centres of `homes` with seeded random headings.
    SimulatedRig(const Maze& maze, const std::vector<Cell>& homes, SimulatedRigSettings settings);

    const SimulatedRigSettings& settings() const { return settings_; }
    const sim::SimulatedArena& arena() const { return *arena_; }
    double time() const { return arena_->time(); }
    PoseSource& poseSource() { return *poseSource_; }
    // Replaces the pose source (e.g. the simulated camera and the tracker).
    void setPoseSource(std::unique_ptr<PoseSource> source) { poseSource_ = std::move(source); }
    GroundTruthPoseSource* groundTruth() { return groundTruth_; }

    // The station side: the newest commands replace the old ones; the pacer sends them.
    void setCommands(const std::vector<DriveCommand>& commands) {
        scheduler_.setCommands(commands);
    }
    void stopAll() { scheduler_.stopAll(); }
    // Tests: the radio goes silent (nothing reaches the robots) while the link is cut.
    void setLinkCut(bool cut) { linkCut_ = cut; }
    bool linkUp() const { return !linkCut_; }

    // Advances the whole rig by one physics step: pacer -> link -> robots' decoders -> physics.
    void step();

private:
    SimulatedRigSettings settings_;
    std::unique_ptr<sim::SimulatedArena> arena_;
    radio::RadioCommandScheduler scheduler_;
    sim::SimulatedRadioLink link_;
    std::unique_ptr<PoseSource> poseSource_;
    GroundTruthPoseSource* groundTruth_ = nullptr; // owned by poseSource_ while it is in use
    bool linkCut_ = false;
};

class RigTrialSupervisor;

// The closed loop on the simulated rig, advanced in pieces of rig time: a control cycle at every
// pose update (trackingRate), a physics step in between.
class SimulatedRigLoop {
public:
    SimulatedRigLoop(SimulatedRig& rig, RigTrialSupervisor& supervisor)
        : rig_(rig), supervisor_(supervisor), nextControl_(rig.time()) {}
    // Runs until rig time `until` or until the supervisor has finished; true if it has finished.
    bool runUntil(double until, const std::function<void(const SimulatedRig&)>& afterStep = {});
    const std::vector<DriveCommand>& lastCommands() const { return commands_; }
    // Control cycles run so far.
    long cycles() const { return cycles_; }
    // The caller runs the rig `timeScale` times faster than real time (0: as fast as it can):
    // tells the supervisor the wall time of a control cycle (RigTrialSupervisor::setControlPeriod),
    // the spare time `--planning auto` plans in after the learning. On the caller's thread.
    void setTimeScale(double timeScale);

private:
    SimulatedRig& rig_;
    RigTrialSupervisor& supervisor_;
    double nextControl_;
    long cycles_ = 0;
    std::vector<DriveCommand> commands_;
};

// Runs `supervisor` on `rig` until it has finished or `maxSeconds` of rig time have passed: a
// control cycle at every pose update. With `timeScale` > 0 the rig runs that many times faster than
// real time (it waits on the calling thread, which must not be a UI thread); 0 runs as fast as it
// can. `afterStep` (optional) sees the rig after every physics step. Returns true if the trial
// finished.
bool runOnSimulatedRig(SimulatedRig& rig, RigTrialSupervisor& supervisor, double timeScale,
                       double maxSeconds,
                       const std::function<void(const SimulatedRig&)>& afterStep = {});

} // namespace coopdyna::rig
