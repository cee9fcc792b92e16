// An immutable picture of a running team, published by the engine thread for the views
// (copy-on-publish).
#pragma once

#include "RunCauseText.h"
#include "RunState.h"
#include "experiment/ExperimentConfig.h"
#include "geometry/GroundPose.h"
#include "grid/Maze.h"
#include "learning/DynaParameters.h"

#include <QMetaType>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace coopdyna {

// No arrow in a cell: all four policy values are <= 0 (paper, Figure 1).
inline constexpr std::int8_t kNoArrow = -1;

// One robot's state and learned tables, copied out of its DynaAgent.
struct RobotSnapshot {
    int id = 1; // 1-based
    Cell position;
    Cell home;
    double heading = 0; // radians, from +x towards +y; the direction of its last move
    Leg leg = Leg::Forward;
    std::optional<Cell> target; // the cell the current leg must reach, once known
    int trial = 1;
    int legSteps = 0;
    int legDeadlocks = 0;
    bool finished = false;
    double stepsPerSecond = 0;
    std::vector<std::int8_t> arrows;     // per cell: the Action of PolicyTable::arrow, or kNoArrow
    std::vector<std::uint8_t> knowledge; // per cell: CellKnowledge of its world model
    std::optional<Cell> knownGoal;       // the goal, once its model knows it
    std::vector<float> evaluation[2];    // V for the forward and the back leg

    // On the rig (all empty on the grid executor): the tracked pose on the floor, whether the
    // tracker sees the robot now, whether its radio link is up, and the last command sent to it.
    std::optional<GroundPose> groundPose;
    std::optional<bool> tracked;
    std::optional<bool> linkUp;
    std::string lastCommand;
    // The cell it is driving into (a rig robot mid-step), if any.
    std::optional<Cell> drivingTo;
    // The rate at which the tracker delivers a fresh pose of this robot (per wall second): its
    // command is recomputed on each, so this is the robot's own closed-loop control rate.
    std::optional<double> posesPerSecond;
    // The robot's hypothetical steps per wall second since the run began (the rig, either
    // planning mode: RigTrialSupervisor::planningRate).
    std::optional<double> planningPerSecond;
};

// Where a robot's world model no longer matches the world (issue 29: the maze changed during the
// run): cells it believes blocked that are free, and cells it believes free that are blocked.
struct StaleKnowledge {
    std::vector<Cell> believedBlocked;
    std::vector<Cell> believedFree;
    int count() const { return static_cast<int>(believedBlocked.size() + believedFree.size()); }
};
StaleKnowledge staleKnowledge(const RobotSnapshot& robot, const Maze& world);

// The heading of a move in `a`'s direction (RobotSnapshot::heading: radians from +x towards +y,
// +y down the rows).
double headingOf(Action a);

class DynaAgent;
// Copies an agent's position, leg, target, arrows, world-model knowledge and both evaluations.
void copyAgentTables(RobotSnapshot& r, const DynaAgent& agent);

struct TeamSnapshot {
    Maze maze;
    ExperimentMode mode = ExperimentMode::Cooperative;
    EngineState state = EngineState::Idle;
    int run = 0;
    long tick = 0;
    double ticksPerSecond = 0;
    // The rig: the seconds ticksPerSecond (decisions per wall second) is averaged over (issue 27:
    // over half a second, 0.4 decisions/s read as 0 or 2).
    double rateWindowSeconds = 0;
    double planningStepsPerSecond = 0;
    std::vector<RobotSnapshot> robots;

    // The rig's rates (rig only): camera frames per second, tracking milliseconds per frame,
    // control cycles per second.
    bool rig = false;
    double cameraFps = 0;
    double trackingMsPerFrame = 0;
    double controlRate = 0;
    // Why the trial is held: every fault of the rig that holds now (files/RunCause.h: LinkLost,
    // CameraGone, TrackingLost, Placement) with its detail, most urgent first; all of them are
    // shown until each clears (the E-STOP is the state, EngineState::EmergencyStopped).
    std::vector<RunCauseNotice> faults;
    bool holds(RunCause cause) const;
    // Rig time (simulated rig): rig seconds per wall second; rates per rig second beside the wall
    // ones when it is not 1.
    double timeScale = 1.0;
    double rigCameraFps = 0;   // camera frames per rig second
    double rigControlRate = 0; // control cycles per rig second
};

using TeamSnapshotPtr = std::shared_ptr<const TeamSnapshot>;

} // namespace coopdyna

Q_DECLARE_METATYPE(coopdyna::TeamSnapshotPtr)
