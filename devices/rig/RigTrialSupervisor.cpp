#include "rig/RigTrialSupervisor.h"

#include "experiment/Checkpoint.h"
#include "grid/MazeChange.h"

#include <algorithm>
#include <stdexcept>

namespace coopdyna::rig {

namespace {

// The configuration checked before the team is built from it.
const ExperimentConfig& checkedForTheRig(const ExperimentConfig& config,
                                         const ControllerParameters& control) {
    if (!config.symmetric())
        throw std::invalid_argument("the rig runs the symmetric or cooperative mode: classic Dyna "
                                    "puts the robot back home after each trip");
    if (auto problem = validate(config)) throw std::invalid_argument(*problem);
    if (auto problem = validate(control)) throw std::invalid_argument(*problem);
    return config;
}

} // namespace

// The team is the grid executor's (same seeds, so a rig run and a grid run of one seed start
// alike). Symmetric legs end at home, so a robot whose trials are done is parked there; a capped
// robot stays where it is, stopped, and the others see it as a robot ahead.
RigTrialSupervisor::RigTrialSupervisor(const Maze& maze, const ExperimentConfig& config,
                                       ControllerParameters control, int run)
    : maze_(maze), homes_(robotHomes(maze, config.robots)),
      team_(maze, checkedForTheRig(config, control), run) {
    team_.onLegEnded = [this](const LegRecord& leg) {
        if (onLegEnded) onLegEnded(leg);
    };
    team_.onTrace = [this](const TraceRecord& trace) {
        if (onTrace) onTrace(trace);
    };
    controllers_.assign(static_cast<std::size_t>(config.robots),
                        PositionHeadingController(control));
    drives_.resize(static_cast<std::size_t>(config.robots));
    timing_.stepsPerRealStep.resize(static_cast<std::size_t>(config.robots));
    timing_.stepsAfterLearning.resize(static_cast<std::size_t>(config.robots));
    windowStart_.assign(static_cast<std::size_t>(config.robots), 0);
    windowOpen_.assign(static_cast<std::size_t>(config.robots), 0);
    afterLearning_.assign(static_cast<std::size_t>(config.robots), 0);
    if (config.planning == PlanningMode::Auto)
        shadow_ = std::make_unique<RigShadowPlanner>(team_, config, run, timing_);
}

RigTrialSupervisor::~RigTrialSupervisor() = default;

GridExecutor& RigTrialSupervisor::mutableTeam() {
    if (shadow_) shadow_->drop(false);
    return team_;
}

double RigTrialSupervisor::planningRate(int r) const {
    const std::size_t i = static_cast<std::size_t>(r);
    if (!firstUpdate_ || i >= plannedAtDue_.size()) return 0;
    const double seconds = std::chrono::duration<double>(lastDue_ - *firstUpdate_).count();
    return seconds > 0 ? static_cast<double>(plannedAtDue_[i] - plannedAtStart_[i]) / seconds : 0;
}

// Dyna's order for the minimum: right after a robot has learned its real step it makes its K
// hypothetical steps here, on the live learner with its own random stream (what fixed K does
// inside realStep; tens of microseconds for K = 100), before the next decision. So every real step
// has at least K whatever the planning thread did. The decision is issued only in the next control
// cycle, so the robots that learned go on planning here, in turns of kStopCheckSteps, until
// kAfterLearningShare of the control period has passed since this cycle began: the
// planning that reads the step just learned, before the decision, with no other thread to wait
// for. The thread's planning of the drive comes on top, within what the cap leaves.
void RigTrialSupervisor::planAfterLearning(const std::vector<char>& learned) {
    if (!shadow_) return;
    const long k = team_.config().params.planningSteps;
    const long cap = team_.config().planningCap;
    const std::atomic<bool> stopAtOnce{true};
    const auto& robots = team_.robots();
    const auto planned = [&](std::size_t r) { return robots[r].agent.plannedSteps(); };
    for (int r = 0; r < static_cast<int>(learned.size()); ++r)
        if (learned[static_cast<std::size_t>(r)] && k > 0) team_.plan(r, stopAtOnce, k, k);
    const auto deadline = cycleBegan_ + std::chrono::duration_cast<Clock::duration>(
                                            controlPeriod_ * kAfterLearningShare);
    const long chunk = DynaAgent::kStopCheckSteps;
    for (bool more = true; more && Clock::now() < deadline;) {
        more = false;
        for (std::size_t r = 0; r < learned.size() && Clock::now() < deadline; ++r) {
            if (!learned[r] || robots[r].finished) continue;
            if (planned(r) - windowStart_[r] + chunk > cap) continue;
            more = team_.plan(static_cast<int>(r), stopAtOnce, chunk, chunk) > 0 || more;
        }
    }
    // The thread's budget for the drive is the cap less all this (RigShadowPlanner::resume: cap - K
    // - ...).
    for (std::size_t r = 0; r < learned.size(); ++r)
        if (learned[r])
            shadow_->plannedAfterLearning(r, std::max(0L, planned(r) - windowStart_[r] - k));
}

void RigTrialSupervisor::recordRealStep(std::size_t r, long plannedNow) {
    timing_.stepsPerRealStep[r].push_back(plannedNow - windowStart_[r]);
    timing_.stepsAfterLearning[r].push_back(afterLearning_[r]);
    windowOpen_[r] = 0;
}

bool RigTrialSupervisor::betweenSteps() const {
    return std::none_of(drives_.begin(), drives_.end(),
                        [](const Drive& d) { return d.active || d.done; });
}

void RigTrialSupervisor::restore(std::string_view checkpoint, const std::string& source,
                                 bool holdUntilPlaced) {
    // The shadows copy agents that are about to be replaced: their interval is dropped.
    if (shadow_) shadow_->drop(true);
    std::fill(windowOpen_.begin(), windowOpen_.end(), 0); // the steps' windows end here
    restoreCheckpoint(team_, checkpoint, source);         // throws before changing anything
    maze_ = team_.maze(); // the world as the checkpoint has it (with the changes up to it)
    for (auto& d : drives_)
        d = Drive{};
    for (auto& c : controllers_)
        c.reset();
    holds_.restart(holdUntilPlaced);
}

std::vector<std::string> RigTrialSupervisor::acceptTrackedCells() {
    if (!holds_.awaitingPlacement())
        throw std::invalid_argument("no robot is waiting to be placed: nothing to accept");
    const int n = static_cast<int>(team_.robots().size());
    std::vector<Cell> to(static_cast<std::size_t>(n));
    for (int r = 0; r < n; ++r) {
        const std::optional<Cell> seen = static_cast<std::size_t>(r) < holds_.seen().size()
                                             ? holds_.seen()[static_cast<std::size_t>(r)]
                                             : std::nullopt;
        if (!seen)
            throw std::invalid_argument("robot " + std::to_string(r + 1) +
                                        " is not seen: it cannot go on from where it is");
        to[static_cast<std::size_t>(r)] = *seen;
    }
    std::vector<Cell> from(static_cast<std::size_t>(n));
    for (int r = 0; r < n; ++r)
        from[static_cast<std::size_t>(r)] =
            team_.robots()[static_cast<std::size_t>(r)].agent.position();
    mutableTeam().relocate(to); // throws before changing anything
    std::vector<std::string> moved;
    for (int r = 0; r < n; ++r)
        if (from[static_cast<std::size_t>(r)] != to[static_cast<std::size_t>(r)])
            moved.push_back("robot " + std::to_string(r + 1) + ": " +
                            cellText(from[static_cast<std::size_t>(r)]) + " -> " +
                            cellText(to[static_cast<std::size_t>(r)]));
    for (auto& d : drives_)
        d = Drive{};
    for (auto& c : controllers_)
        c.reset();
    holds_.placed();
    return moved;
}

void RigTrialSupervisor::changeMaze(const Maze& next) {
    team_.changeMaze(next); // throws before changing anything
    maze_ = team_.maze();
}

std::optional<Cell> RigTrialSupervisor::drivingTo(int r) const {
    const Drive& drive = drives_[static_cast<std::size_t>(r)];
    if (!drive.active) return std::nullopt;
    return drive.target;
}

bool RigTrialSupervisor::inPlace(int r, const std::optional<Cell>& seenCell) const {
    if (!seenCell) return false;
    const std::size_t i = static_cast<std::size_t>(r);
    if (*seenCell == team_.robots()[i].agent.position()) return true;
    return (drives_[i].active || drives_[i].done) && *seenCell == drives_[i].target;
}

// The planning thread plans on the shadows only, so an update reads the agents at once. One
// planning interval per real step: it starts at the end of the update that learned the steps (and
// made the K after them), or of the first update (RigShadowPlanner::resume), runs through the
// decision and the drive, and is swapped in by the cycle that sees the last drive arrive, before it
// learns the steps (RigShadowPlanner::closeAtDecision).
std::vector<DriveCommand>
RigTrialSupervisor::update(double now, const std::vector<std::optional<GroundPose>>& poses,
                           bool linkUp) {
    const auto began = Clock::now();
    if (shadow_) shadow_->resetStopWait();
    cycleBegan_ = began;
    if (!firstUpdate_) {
        firstUpdate_ = began;
        lastDue_ = began;
        for (const RobotRun& robot : team_.robots()) {
            plannedAtStart_.push_back(robot.agent.plannedSteps());
            plannedAtDue_.push_back(robot.agent.plannedSteps());
        }
    }
    const long ticksBefore = team_.ticks();
    decidedAt_.reset();
    std::vector<DriveCommand> commands = updateHeld(now, poses, linkUp);
    resumePlanning(); // after the learning: the copy is part of this cycle's work
    const auto ended = Clock::now();
    const auto seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
    // The decision that was due is issued when decide() returns (the drives' first commands go
    // out with this cycle's). What this cycle does after it — every robot stayed, so the steps
    // are learned and planned on at once — belongs to the next decision.
    if (team_.ticks() != ticksBefore && due_ && decidedAt_) {
        timing_.dueToIssued.push_back(seconds(*decidedAt_ - *due_));
        timing_.work.push_back(workBeforeDecision_ + seconds(*decidedAt_ - began));
        timing_.stopWait.push_back(stopWaitBeforeDecision_ + stopWaitAtDecision_);
        due_.reset();
    }
    if (dueThisCycle_) { // this cycle saw the last drive arrive (or every robot stayed)
        dueThisCycle_ = false;
        due_ = decidedAt_.value_or(began);
        workBeforeDecision_ = seconds(ended - *due_);
        stopWaitBeforeDecision_ = stopWait() - (decidedAt_ ? stopWaitAtDecision_ : 0);
    }
    return commands;
}

std::vector<DriveCommand>
RigTrialSupervisor::updateHeld(double now, const std::vector<std::optional<GroundPose>>& poses,
                               bool linkUp) {
    const int n = static_cast<int>(team_.robots().size());
    std::vector<DriveCommand> commands(static_cast<std::size_t>(n), DriveCommand::stop());
    const double dt = lastUpdate_ < 0 ? 0.0 : now - lastUpdate_;
    lastUpdate_ = now;
    const double side = maze_.cellSide();
    std::vector<Cell> cells(static_cast<std::size_t>(n));
    std::vector<std::optional<Cell>> seen(static_cast<std::size_t>(n));
    for (int r = 0; r < n; ++r)
        if (static_cast<std::size_t>(r) < poses.size() && poses[static_cast<std::size_t>(r)]) {
            const GroundPose& p = *poses[static_cast<std::size_t>(r)];
            cells[static_cast<std::size_t>(r)] = cellAtGround(p.x, p.y, side);
            seen[static_cast<std::size_t>(r)] = cells[static_cast<std::size_t>(r)];
        }
    const bool changed = holds_.update(
        seen, linkUp, finished(),
        [this](int r, const std::optional<Cell>& at) { return inPlace(r, at); },
        [this](int r) { return team_.robots()[static_cast<std::size_t>(r)].agent.position(); });
    if (changed) {
        for (auto& c : controllers_)
            c.reset();
        if (onPauseChanged) onPauseChanged(holds_.pause());
    }
    if (holds_.pause() != PauseCause::None || finished()) return commands;

    const bool driving =
        std::any_of(drives_.begin(), drives_.end(), [](const Drive& d) { return d.active; });
    if (!driving && holdBeforeDecision_ && betweenSteps()) return commands; // Stop's end
    if (!driving) {
        if (beforeDecision) beforeDecision(*this);
        decide();
        decidedAt_ = Clock::now();
        stopWaitAtDecision_ = stopWait();
    }

    for (int r = 0; r < n; ++r) {
        Drive& drive = drives_[static_cast<std::size_t>(r)];
        if (!drive.active) continue;
        const GroundPose& pose = *poses[static_cast<std::size_t>(r)];
        PositionHeadingController& controller = controllers_[static_cast<std::size_t>(r)];
        const GroundPose target = cellCentre(drive.target, side);
        if (controller.arrived(pose, target)) {
            // Arrival within the radius is the end of the real step (section 3.4).
            drive.active = false;
            drive.done = true;
            controller.reset();
            continue;
        }
        // The cell must be clear first: a robot that moved on in the same tick may still be in it.
        bool clear = true;
        for (int o = 0; o < n; ++o)
            if (o != r && cells[static_cast<std::size_t>(o)] == drive.target) clear = false;
        if (clear)
            commands[static_cast<std::size_t>(r)] = controller.update(pose, target, dt);
        else
            controller.reset();
    }
    if (std::none_of(drives_.begin(), drives_.end(), [](const Drive& d) { return d.active; })) {
        // update() keeps the cycle's start (or the decision's end) as the moment.
        dueThisCycle_ = true;
        std::vector<char> learns(drives_.size());
        for (std::size_t r = 0; r < drives_.size(); ++r)
            learns[r] = drives_[r].done;
        if (shadow_) shadow_->closeAtDecision();
        const auto planned = [this](std::size_t r) {
            return team_.robots()[r].agent.plannedSteps();
        };
        for (std::size_t r = 0; r < drives_.size(); ++r) {
            if (!learns[r]) continue;
            if (windowOpen_[r]) recordRealStep(r, planned(r)); // the last step's window ends
            windowStart_[r] = planned(r);
        }
        learnSteps();
        planAfterLearning(learns);
        lastDue_ = Clock::now();
        for (std::size_t r = 0; r < drives_.size(); ++r) {
            if (learns[r]) {
                afterLearning_[r] = planned(r) - windowStart_[r];
                windowOpen_[r] = 1;
                if (team_.robots()[r].finished) recordRealStep(r, planned(r)); // nothing follows
            }
            plannedAtDue_[r] = planned(r);
        }
    }
    return commands;
}

// The steps are learned together once the last drive has arrived, in robot order: the order in
// which the robots arrive (their speeds, the floor, the camera's timing) must not change what they
// learn, or a run would depend on more than its seed (docs/rig.md, "Synchronous decisions").
void RigTrialSupervisor::learnSteps() {
    for (int r = 0; r < static_cast<int>(drives_.size()); ++r) {
        Drive& drive = drives_[static_cast<std::size_t>(r)];
        if (!drive.done) continue;
        drive.done = false;
        team_.apply(r, drive.move);
    }
}

// One synchronous decision for every robot still learning, as in GridExecutor::tick(): each draws
// from eq. (1) and looks only at the cell ahead (section 3.2); the team's deadlock resolver settles
// clashes. A parked robot is part of the scene: its cell counts as an obstacle (docs/rig.md,
// "parking"). Robots that do not move have ended their step, the others start a drive; all learn
// their steps together when the last drive arrives (learnSteps).
void RigTrialSupervisor::decide() {
    const std::vector<RobotRun>& robots = team_.robots();
    Maze scene = maze_;
    for (const RobotRun& robot : robots)
        if (robot.finished) scene.setObstacle(robot.agent.position(), true);
    const std::vector<TeamMove> moves = team_.decide(scene);
    for (int r = 0; r < static_cast<int>(robots.size()); ++r) {
        if (robots[static_cast<std::size_t>(r)].finished) continue;
        const TeamMove& m = moves[static_cast<std::size_t>(r)];
        if (m.outcome == StepOutcome::Moved && m.action) {
            drives_[static_cast<std::size_t>(r)] = {
                true, false, m,
                neighbour(robots[static_cast<std::size_t>(r)].agent.position(), *m.action)};
            controllers_[static_cast<std::size_t>(r)].reset();
        } else {
            // A robot that does not move has ended its step; it learns it with the others.
            drives_[static_cast<std::size_t>(r)] = {
                false, true, m, robots[static_cast<std::size_t>(r)].agent.position()};
        }
    }
}

} // namespace coopdyna::rig
