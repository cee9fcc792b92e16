// Trials on the rig (paper, sections 3.2 and 3.4): the grid executor's team, with each real step
// a drive.
#pragma once

#include "control/PositionHeadingController.h"
#include "experiment/ExperimentConfig.h"
#include "experiment/GridExecutor.h"
#include "files/RunCause.h"
#include "grid/Maze.h"

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace coopdyna::rig {

// Why the robots are stopped and the trial waits.
// Placement: a resumed trial waits until every robot stands in its checkpoint cell (docs/rig.md,
// "Resuming a rig session").
enum class PauseCause { None, EmergencyStop, LinkLost, TrackingLost, Placement };
const char* pauseCauseName(PauseCause cause);
// The one mapping onto the run's typed causes (files/RunCause.h), for the window's faults,
// events.log and coopdyna-cli run's log: None -> nothing.
std::optional<RunCause> runCauseOf(PauseCause cause);

class PlanningThread;

// How quickly the decisions follow the drives, in wall seconds, one entry per decision after the
// first (docs/rig.md, "Planning that fills the drive time"). A decision is due when the control
// cycle that sees the last drive of the tick arrive begins; it is issued when decide() returns
// in the next cycle (a drive's first command goes out with that cycle's poses).
struct DecisionTiming {
    std::vector<double> dueToIssued; // includes the wait for the next control cycle
    // The supervisor's own work between the two moments: learning the steps, the top-up to K,
    // deciding, and waiting for the planning thread to stop (planning's only share of the delay).
    std::vector<double> work;
    std::vector<double> stopWait; // of `work`: waiting for the planning thread to stop
    // Hypothetical steps each robot made for each decision (auto: on the planning thread plus the
    // top-up to K; fixed: K), per robot, in decision order.
    std::vector<std::vector<long>> stepsPerDecision;
};

class RigTrialSupervisor {
public:
    // Throws std::invalid_argument for a configuration the rig cannot run (classic Dyna puts a
    // robot back home after each trip, which a real arena cannot do).
    RigTrialSupervisor(const Maze& maze, const ExperimentConfig& config,
                       ControllerParameters control, int run);
    RigTrialSupervisor(const RigTrialSupervisor&) = delete; // the executor's callbacks hold `this`
    RigTrialSupervisor& operator=(const RigTrialSupervisor&) = delete;
    ~RigTrialSupervisor();

    const Maze& maze() const { return maze_; }
    const std::vector<Cell>& homes() const { return homes_; }
    // The robots and the team stop the planning thread (`--planning auto`) first: what they return
    // may be read until the next update() or resumePlanning(), and no other thread touches it.
    const std::vector<RobotRun>& robots() const {
        holdPlanning();
        return team_.robots();
    }
    // The team's learning: the same agents, channel and deadlock rule as a grid run, stepped by
    // the drives (its checkpoints work as for a grid run).
    const GridExecutor& team() const {
        holdPlanning();
        return team_;
    }
    GridExecutor& team() {
        holdPlanning();
        return team_;
    }

    // `--planning auto` (PlanningMode::Auto): between two decisions every robot plans on the
    // planning thread (never the caller's): at least K steps per decision (what the thread has not
    // done by the time the decision is due is done then, on the caller's thread), at most the
    // config's planningCap, and no more once the decision is due. update() stops the thread before
    // it reads an agent (a cycle in the middle of the drives reads none) and lets it plan on when
    // it returns; robots() and team() stop it; a caller that has read them and wants the thread
    // to go on (the app after a snapshot) calls resumePlanning(). Fixed K: no thread, nothing
    // changes.
    bool autoPlanning() const { return planner_ != nullptr; }
    void resumePlanning();
    // The planning thread is planning now (false once every robot has reached the cap).
    bool planningNow() const;
    // The decisions' timing so far, and robot r's hypothetical steps per wall second since the
    // first update (both planning modes).
    const DecisionTiming& decisionTiming() const { return timing_; }
    double planningRate(int r) const;
    bool finished() const { return team_.finished(); }
    PauseCause pause() const { return pause_; }
    long ticks() const { return team_.ticks(); }

    // One control cycle at time `now` (s) from the tracked poses (one per robot) and the link's
    // state: the commands to send now, one per robot.
    std::vector<DriveCommand>
    update(double now, const std::vector<std::optional<GroundPose>>& poses, bool linkUp);

    // The operator's emergency stop: every robot gets stop and the trial waits until it is
    // released.
    void setEmergencyStop(bool engaged) { emergencyStop_ = engaged; }
    bool emergencyStop() const { return emergencyStop_; }
    // The robots (0-based) without a fresh pose at the last update: the ones a TrackingLost names.
    const std::vector<int>& lostRobots() const { return lost_; }
    // The pause cause for the operator, naming the lost robots ("tracking lost: robot 2") or the
    // robots to place ("robot 2 is in (3,4); place it in (5,6)").
    std::string pauseReason() const;

    // No robot is driving: every robot has ended its last real step, so the team's checkpoint
    // (experiment/Checkpoint.h) is the state of the arena. Checkpoints are written only then.
    bool betweenSteps() const;
    // Continues from `checkpoint` (a checkpoint of this run's team, written when betweenSteps()).
    // Throws CheckpointError naming `source` and changes nothing on a bad text. With
    // `holdUntilPlaced`, no robot drives until every robot is seen in its checkpoint cell (the
    // hardware rig: the operator places them; pause cause Placement).
    void restore(std::string_view checkpoint, const std::string& source, bool holdUntilPlaced);
    bool awaitingPlacement() const { return awaitPlacement_; }
    // True when the placement hold began after an outage (link or tracking lost) rather than on
    // restore: the trial was paused, a robot was moved meanwhile (carried, or a restarted
    // simulator put it back home), and it must stand where its agent believes before it drives on.
    bool placementAfterOutage() const { return placementAfterOutage_; }
    // Every cause that holds at the last update, most urgent first (pause() is the first): the
    // camera gone and the radio lost together are both listed.
    const std::vector<PauseCause>& causes() const { return causes_; }
    // While awaiting placement, from the last update: one line per robot out of its cell (or
    // unseen), "robot 2 is in (3,4); place it in (5,6)" with cells as (row,col).
    const std::vector<std::string>& misplaced() const { return misplaced_; }

    std::function<void(const LegRecord&)> onLegEnded;
    std::function<void(const TraceRecord&)> onTrace;
    std::function<void(PauseCause)> onPauseChanged;

private:
    struct Drive {
        bool active = false; // driving to `target`
        bool done = false;   // its step is over (arrived, or no drive): `move` waits to be learned
        TeamMove move;
        Cell target;
    };

    using Clock = std::chrono::steady_clock;
    std::vector<DriveCommand>
    updateHeld(double now, const std::vector<std::optional<GroundPose>>& poses, bool linkUp);
    void holdPlanning() const; // stops the planning thread (and counts the wait)
    // The decision that is due: the top-up to K and the count of each robot's steps.
    void closePlanningInterval();
    // The decision step: every robot's move from the team's deadlock resolver (section 2.4).
    void decide();
    // Once every drive has arrived: each robot learns its step, in robot order (as a grid
    // executor tick), whatever order the drives arrived in.
    void learnSteps();
    void setPause(PauseCause cause);

    Maze maze_;
    std::vector<Cell> homes_;
    GridExecutor team_;
    std::vector<PositionHeadingController> controllers_;
    std::vector<Drive> drives_;
    PauseCause pause_ = PauseCause::None;
    bool emergencyStop_ = false;
    std::vector<int> lost_;
    // Where robot r may stand without a placement hold: its agent's cell, or, mid-drive, the
    // drive's target.
    bool inPlace(int r, const std::optional<Cell>& seenCell) const;
    bool awaitPlacement_ = false;
    bool placementAfterOutage_ = false;
    bool outage_ = false; // the last update paused for a lost link or lost tracking
    std::vector<PauseCause> causes_;
    std::vector<std::string> misplaced_;
    double lastUpdate_ = -1.0;

    std::unique_ptr<PlanningThread> planner_; // auto planning only
    mutable double stopWait_ = 0;             // this update's wait for the planning thread
    DecisionTiming timing_;
    std::optional<Clock::time_point> due_; // the decision due, from this cycle's start
    bool dueThisCycle_ = false;
    double workBeforeDecision_ = 0; // the work of the cycle that saw the last arrival
    double stopWaitBeforeDecision_ = 0;
    std::optional<Clock::time_point> firstUpdate_;
    Clock::time_point lastDue_;
    std::vector<long> plannedAtStart_; // each agent's plannedSteps() at the first update
    std::vector<long> plannedAtDue_;   // ... and at the last decision due
};

} // namespace coopdyna::rig
