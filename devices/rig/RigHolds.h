// Why a rig trial's robots are held, cycle by cycle: the operator's E-STOP and Pause, a lost radio
// link, robots the camera does not see, and the placement hold (after a resume, or after an outage
// in which a robot may have been moved), with the words the operator reads.
#pragma once

#include "files/RunCause.h"
#include "grid/GridTypes.h"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace coopdyna::rig {

// Why the robots are stopped and the trial waits.
// Placement: a resumed trial waits until every robot stands in its checkpoint cell (docs/rig.md,
// "Resuming a rig session").
enum class PauseCause { None, EmergencyStop, OperatorPause, LinkLost, TrackingLost, Placement };
const char* pauseCauseName(PauseCause cause);
// The one mapping onto the run's typed causes (files/RunCause.h), for the window's faults,
// events.log and coopdyna-cli run's log: None -> nothing.
std::optional<RunCause> runCauseOf(PauseCause cause);

class RigHolds {
public:
    // Robot r may stand at `seen` without a placement hold (its agent's cell, or mid-drive the
    // drive's target); `believed`: the cell its agent is in.
    using InPlace = std::function<bool(int robot, const std::optional<Cell>& seen)>;
    using Believed = std::function<Cell(int robot)>;

    // One control cycle: `seen[r]` is the cell robot r's pose puts it in (nullopt: not seen).
    // Returns whether pause() changed.
    bool update(const std::vector<std::optional<Cell>>& seen, bool linkUp, bool finished,
                const InPlace& inPlace, const Believed& believed);

    PauseCause pause() const { return pause_; }
    // Every cause that holds at the last update, most urgent first (pause() is the first).
    const std::vector<PauseCause>& causes() const { return causes_; }
    // The pause cause for the operator, naming the lost robots ("tracking lost: robot 2") or the
    // robots to place ("robot 2 is in (3, 4); place it in (5, 6)").
    std::string reason() const;

    void setEmergencyStop(bool engaged) { emergencyStop_ = engaged; }
    bool emergencyStop() const { return emergencyStop_; }
    void setOperatorPause(bool paused) { operatorPause_ = paused; }
    bool operatorPause() const { return operatorPause_; }
    // The robots (0-based) without a pose at the last update.
    const std::vector<int>& lost() const { return lost_; }
    // Where the last update saw each robot.
    const std::vector<std::optional<Cell>>& seen() const { return seen_; }

    // A restore: with `holdUntilPlaced`, no robot drives until each is seen in its cell.
    void restart(bool holdUntilPlaced);
    // The placement hold ends without the robots moving (recovery in place).
    void placed();
    bool awaitingPlacement() const { return awaitPlacement_; }
    // The placement hold began after an outage (link or tracking lost), not on restore.
    bool placementAfterOutage() const { return placementAfterOutage_; }
    // While awaiting placement: one line per robot out of its cell (or unseen).
    const std::vector<std::string>& misplaced() const { return misplaced_; }

private:
    PauseCause pause_ = PauseCause::None;
    bool emergencyStop_ = false;
    bool operatorPause_ = false;
    std::vector<int> lost_;
    std::vector<std::optional<Cell>> seen_;
    bool awaitPlacement_ = false;
    bool placementAfterOutage_ = false;
    bool outage_ = false; // the last update paused for a lost link or lost tracking
    std::vector<PauseCause> causes_;
    std::vector<std::string> misplaced_;
};

} // namespace coopdyna::rig
