// Trials on the rig (paper, sections 3.2 and 3.4): the grid executor's team, with each real step
// a drive.
#pragma once

#include "control/PositionHeadingController.h"
#include "experiment/ExperimentConfig.h"
#include "experiment/GridExecutor.h"
#include "files/RunCause.h"
#include "grid/Maze.h"
#include "rig/RigDecisionTiming.h"
#include "rig/RigHolds.h"
#include "rig/RigShadowPlanner.h"

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace coopdyna::rig {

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
    // The robots and the team: the planning thread (`--planning auto`) never touches them (it
    // plans on shadow copies), so the caller's thread reads them without waiting, until the next
    // update() or restore().
    const std::vector<RobotRun>& robots() const { return team_.robots(); }
    // The team's learning: the same agents, channel and deadlock rule as a grid run, stepped by
    // the drives (its checkpoints work as for a grid run).
    const GridExecutor& team() const { return team_; }
    // For a caller that steps or changes the team itself (tests): a running planning interval is
    // dropped first, since the live agents may change under its shadows.
    GridExecutor& mutableTeam();

    // `--planning auto` (PlanningMode::Auto): each robot makes K hypothetical steps right after
    // learning its real step (on the caller's thread, as fixed K does), then plans on the planning
    // thread (never the caller's) until its next real step ends, on a shadow copy of its learner
    // taken when the interval starts (the live agents do not change meanwhile), at most the
    // config's planningCap per real step in all. When the last drive arrives the shadows are
    // swapped in if the thread parks within planningSwapBound(); otherwise that interval's
    // planning is discarded. The caller never waits for the planning thread longer than the bound
    // (docs/planners.md, "The shadow"). Fixed K: no thread, nothing changes.
    bool autoPlanning() const { return shadow_ != nullptr; }
    // Starts the next planning interval if none runs (update() does so itself at its end; the
    // thread may still be parking from a discarded interval, then a later call starts it).
    void resumePlanning() {
        if (shadow_) shadow_->resume();
    }
    // How long a decision may wait for the planning thread to park before it discards the
    // interval.
    static constexpr std::chrono::microseconds kPlanningSwapBound = RigShadowPlanner::kSwapBound;
    // Auto: the share of a control period, counted from the start of the cycle that learns the
    // real steps, up to which the supervisor's thread plans the robots that learned (beyond K).
    static constexpr double kAfterLearningShare = 0.5;
    // The wall time between two control cycles of the loop that calls update() (its timer's
    // interval; a simulated rig's tracking period over its time scale). Auto planning plans after
    // the learning for up to kAfterLearningShare of it, since the decision waits for the next
    // cycle anyway. Zero (the default: a loop with no fixed rate): K only. Set on the thread that
    // calls update().
    void setControlPeriod(std::chrono::nanoseconds period) { controlPeriod_ = period; }
    std::chrono::nanoseconds controlPeriod() const { return controlPeriod_; }
    std::chrono::nanoseconds planningSwapBound() const { return kPlanningSwapBound; }
    // The auto planning's shadows and thread (nullptr with fixed K); tests hold its thread there.
    RigShadowPlanner* shadowPlanner() { return shadow_.get(); }
    // The planning thread is planning now (false once every robot has reached the cap).
    bool planningNow() const { return shadow_ && shadow_->planning(); }
    // The decisions' timing so far, and robot r's hypothetical steps per wall second since the
    // first update (both planning modes).
    const DecisionTiming& decisionTiming() const { return timing_; }
    double planningRate(int r) const;
    bool finished() const { return team_.finished(); }
    PauseCause pause() const { return holds_.pause(); }
    long ticks() const { return team_.ticks(); }

    // One control cycle at time `now` (s) from the tracked poses (one per robot) and the link's
    // state: the commands to send now, one per robot.
    std::vector<DriveCommand>
    update(double now, const std::vector<std::optional<GroundPose>>& poses, bool linkUp);

    // The operator's emergency stop: every robot gets stop and the trial waits until it is
    // released.
    void setEmergencyStop(bool engaged) { holds_.setEmergencyStop(engaged); }
    bool emergencyStop() const { return holds_.emergencyStop(); }
    // The operator's Pause on a rig whose robots cannot be frozen (the hardware rig, issue 27):
    // every robot gets stop and is held where it stands, as for a fault; released, each drive
    // goes on to its cell and the run continues.
    void setOperatorPause(bool paused) { holds_.setOperatorPause(paused); }
    // The operator's Stop (issue 27): the drives under way go on to their cells and are learned,
    // then no further decision is made (the robots stand in their cells: a consistency point at
    // the decision the run was stopped at).
    void setHoldBeforeDecision(bool hold) { holdBeforeDecision_ = hold; }
    // Held there: the steps driven are learned and no decision is made.
    bool heldBeforeDecision() const { return holdBeforeDecision_ && betweenSteps(); }
    bool operatorPause() const { return holds_.operatorPause(); }
    // The robots (0-based) without a fresh pose at the last update: the ones a TrackingLost names.
    const std::vector<int>& lostRobots() const { return holds_.lost(); }
    // The pause cause for the operator, naming the lost robots ("tracking lost: robot 2") or the
    // robots to place ("robot 2 is in (3,4); place it in (5,6)").
    std::string pauseReason() const { return holds_.reason(); }

    // No robot is driving: every robot has ended its last real step, so the team's checkpoint
    // (experiment/Checkpoint.h) is the state of the arena. Checkpoints are written only then.
    bool betweenSteps() const;
    // Continues from `checkpoint` (a checkpoint of this run's team, written when betweenSteps()).
    // Throws CheckpointError naming `source` and changes nothing on a bad text. With
    // `holdUntilPlaced`, no robot drives until every robot is seen in its checkpoint cell (the
    // hardware rig: the operator places them; pause cause Placement).
    void restore(std::string_view checkpoint, const std::string& source, bool holdUntilPlaced);
    bool awaitingPlacement() const { return holds_.awaitingPlacement(); }
    // True when the placement hold began after an outage (link or tracking lost) rather than on
    // restore: the trial was paused, a robot was moved meanwhile (carried, or a restarted
    // simulator put it back home), and it must stand where its agent believes before it drives on.
    bool placementAfterOutage() const { return holds_.placementAfterOutage(); }
    // Every cause that holds at the last update, most urgent first (pause() is the first): the
    // camera gone and the radio lost together are both listed.
    const std::vector<PauseCause>& causes() const { return holds_.causes(); }
    // While awaiting placement, from the last update: one line per robot out of its cell (or
    // unseen), "robot 2 is in (3,4); place it in (5,6)" with cells as (row,col).
    const std::vector<std::string>& misplaced() const { return holds_.misplaced(); }

    // Called on the caller's thread right before each decision (every robot stands in its
    // cell): where the app changes the world (issue 29, changeMaze).
    std::function<void(RigTrialSupervisor&)> beforeDecision;
    // The world changes under the team (GridExecutor::changeMaze: the agents find out by
    // sensing); the scene of the next decision is the new maze. Throws std::invalid_argument
    // (nothing changes) where the executor refuses it.
    void changeMaze(const Maze& next);
    // Recovery in place (issue 27): during a placement hold the operator accepts where the camera
    // sees the robots instead of carrying them back; each agent goes on from its robot's tracked
    // cell (GridExecutor::relocate) and the hold ends. A drive of the decision in progress ends
    // where the robot stands, unlearned. Returns what moved ("robot 1: (0, 0) -> (1, 1)"); throws
    // std::invalid_argument naming the robot (not seen, on an obstacle, two in one cell), nothing
    // changed then.
    std::vector<std::string> acceptTrackedCells();
    // The cell robot r (0-based) is driving into, if it is mid-step.
    std::optional<Cell> drivingTo(int r) const;
    std::function<void(const LegRecord&)> onLegEnded;
    std::function<void(const TraceRecord&)> onTrace;
    std::function<void(PauseCause)> onPauseChanged;
    // The planning shadows' random streams (auto planning; empty otherwise; while an interval runs,
    // as it began) and whether a discarded interval's steps are still unknown (the thread has not
    // parked since): what a recording's checkpoint needs besides the team's (it waits while one
    // is pending).
    std::vector<std::string> shadowStreams() const {
        return shadow_ ? shadow_->streams() : std::vector<std::string>{};
    }
    bool discardPending() const { return shadow_ && shadow_->discardPending(); }
    // The recording's hook on the team's decisions, learning and planning (GridExecutor::
    // setObserver), kept alive with the supervisor (nullptr: none).
    void setObserver(std::shared_ptr<DecisionObserver> observer) {
        observer_ = std::move(observer);
        team_.setObserver(observer_.get());
    }
    const std::shared_ptr<DecisionObserver>& observer() const { return observer_; }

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
    // After the learning of the real steps: K hypothetical steps for each robot that learned, and
    // more, in turns, until kAfterLearningShare of the control period has passed since the cycle
    // began (the decision is issued only in the next cycle, so that time delays nothing;
    // docs/planners.md, "Planning right after the learning"). Counted against the cap.
    void planAfterLearning(const std::vector<char>& learned);
    // One entry per real step of robot r in decisionTiming(): the window since its learning.
    void recordRealStep(std::size_t r, long plannedNow);
    // The decision step: every robot's move from the team's deadlock resolver (section 2.4).
    void decide();
    // Once every drive has arrived: each robot learns its step, in robot order (as a grid
    // executor tick), whatever order the drives arrived in.
    void learnSteps();
    // This update's wait for the planning thread so far (auto planning; 0 otherwise).
    double stopWait() const { return shadow_ ? shadow_->stopWait() : 0; }

    Maze maze_;
    std::vector<Cell> homes_;
    std::shared_ptr<DecisionObserver> observer_; // before team_: the team reports to it
    GridExecutor team_;
    std::vector<PositionHeadingController> controllers_;
    std::vector<Drive> drives_;
    RigHolds holds_;
    bool holdBeforeDecision_ = false;
    // Where robot r may stand without a placement hold: its agent's cell, or, mid-drive, the
    // drive's target.
    bool inPlace(int r, const std::optional<Cell>& seenCell) const;
    double lastUpdate_ = -1.0;

    DecisionTiming timing_;
    // The decision due: from the start of the cycle that saw the last drive arrive, or from the
    // end of the decision in whose cycle every robot stayed.
    std::optional<Clock::time_point> due_;
    bool dueThisCycle_ = false;
    std::optional<Clock::time_point> decidedAt_; // this cycle's decide() returned then
    double stopWaitAtDecision_ = 0;              // ... and this cycle's stop wait until then
    double workBeforeDecision_ = 0; // the work from the moment it was due to its cycle's end
    double stopWaitBeforeDecision_ = 0;
    std::optional<Clock::time_point> firstUpdate_;
    Clock::time_point lastDue_;
    std::vector<long> plannedAtStart_; // each agent's plannedSteps() at the first update
    std::vector<long> plannedAtDue_;   // ... and at the last decision due
    // Per robot, its plannedSteps() just before it learned its last real step, whether that step's
    // window is still open (it gets its entry at the next learning), and what the supervisor
    // planned right after that learning.
    std::vector<long> windowStart_;
    std::vector<char> windowOpen_;
    std::vector<long> afterLearning_;
    Clock::time_point cycleBegan_;              // the start of the running update()
    std::chrono::nanoseconds controlPeriod_{0}; // setControlPeriod
    std::unique_ptr<RigShadowPlanner> shadow_;  // auto planning only; last: it uses team_, timing_
};

} // namespace coopdyna::rig
