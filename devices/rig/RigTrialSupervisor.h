// Trials on the rig (paper, sections 3.2 and 3.4): the grid executor's team, with each real step
// a drive.
#pragma once

#include "control/PositionHeadingController.h"
#include "experiment/ExperimentConfig.h"
#include "experiment/GridExecutor.h"
#include "grid/Maze.h"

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

class RigTrialSupervisor {
public:
    // Throws std::invalid_argument for a configuration the rig cannot run (classic Dyna puts a
    // robot back home after each trip, which a real arena cannot do).
    RigTrialSupervisor(const Maze& maze, const ExperimentConfig& config,
                       ControllerParameters control, int run);
    RigTrialSupervisor(const RigTrialSupervisor&) = delete; // the executor's callbacks hold `this`
    RigTrialSupervisor& operator=(const RigTrialSupervisor&) = delete;

    const Maze& maze() const { return maze_; }
    const std::vector<Cell>& homes() const { return homes_; }
    const std::vector<RobotRun>& robots() const { return team_.robots(); }
    // The team's learning: the same agents, channel and deadlock rule as a grid run, stepped by
    // the drives (its checkpoints work as for a grid run).
    const GridExecutor& team() const { return team_; }
    GridExecutor& team() { return team_; }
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
};

} // namespace coopdyna::rig
