#include "rig/RigTrialSupervisor.h"

#include "experiment/Checkpoint.h"
#include "grid/MazeChange.h"
#include "replay/TeamReplay.h"
#include "rig/PlanningThread.h"

#include <algorithm>
#include <stdexcept>

namespace coopdyna::rig {

const char* pauseCauseName(PauseCause cause) {
    switch (cause) {
    case PauseCause::None:
        return "running";
    case PauseCause::EmergencyStop:
        return "emergency stop";
    case PauseCause::OperatorPause:
        return "paused by the operator";
    case PauseCause::LinkLost:
        return "radio link lost";
    case PauseCause::TrackingLost:
        return "tracking lost";
    case PauseCause::Placement:
        return "waiting for the robots to be placed";
    }
    return "?";
}

std::optional<RunCause> runCauseOf(PauseCause cause) {
    switch (cause) {
    case PauseCause::None:
        return std::nullopt;
    case PauseCause::EmergencyStop:
        return RunCause::EmergencyStop;
    case PauseCause::OperatorPause:
        return RunCause::OperatorPause;
    case PauseCause::LinkLost:
        return RunCause::LinkLost;
    case PauseCause::TrackingLost:
        return RunCause::TrackingLost;
    case PauseCause::Placement:
        return RunCause::Placement;
    }
    return std::nullopt;
}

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
    if (config.planning == PlanningMode::Auto) {
        // Each shadow starts as a copy of its robot's learner (same grid, same parameters: the
        // buffers every later copy reuses) and plans with its own random stream.
        const std::uint64_t seed = runSeed(config.seed, run);
        for (int r = 0; r < config.robots; ++r)
            shadows_.push_back({team_.robots()[static_cast<std::size_t>(r)].agent,
                                Random(mixSeed(seed, 300 + static_cast<std::uint64_t>(r)))});
        open_.assign(static_cast<std::size_t>(config.robots), 0);
        for (const PlanningShadow& shadow : shadows_)
            streamsAtStart_.push_back(shadow.rng);
        budget_.assign(static_cast<std::size_t>(config.robots), 0);
        plannedSinceDue_.assign(static_cast<std::size_t>(config.robots), 0);
        plannedThisInterval_.assign(static_cast<std::size_t>(config.robots), 0);
        planner_ = std::make_unique<PlanningThread>(
            config.robots, [this](int r, const std::atomic<bool>& stop, long max) {
                if (planningGate_) planningGate_(r);
                PlanningShadow& shadow = shadows_[static_cast<std::size_t>(r)];
                return shadow.agent.planUntil(shadow.rng, stop, 0, max);
            });
    }
}

RigTrialSupervisor::~RigTrialSupervisor() = default;

// A recording replays the thread's slices (replay/TeamReplay.h).
static_assert(PlanningThread::kSliceSteps == replay::kShadowSliceSteps);

// While an interval runs the thread draws from the shadows' streams: theirs as it began.
std::vector<std::string> RigTrialSupervisor::shadowStreams() const {
    std::vector<std::string> states;
    for (std::size_t r = 0; r < shadows_.size(); ++r)
        states.push_back(intervalOpen_ ? streamsAtStart_[r].state() : shadows_[r].rng.state());
    return states;
} // the planning thread stops and joins first

// A new interval once the last one is over and the thread has parked (at once after a swap; after
// a discard, when the thread next runs and sees its stop flag): the live agents are copied to the
// shadows here, on the caller's thread, and do not change until the interval ends (a cycle in the
// middle of the drives writes no agent; the decision reads them). Each robot may plan what the
// cap leaves it besides the K after the learning. Never waits: a thread not parked yet is tried
// again at the next cycle.
void RigTrialSupervisor::resumePlanning() {
    if (!planner_ || intervalOpen_ || team_.finished() || !planner_->parked()) return;
    if (lastDiscarded_) { // the thread has parked: its counts of the discarded interval are final
        std::vector<long> discarded(open_.size(), 0);
        for (std::size_t r = 0; r < open_.size(); ++r)
            if (open_[r]) discarded[r] = planner_->planned(static_cast<int>(r));
        for (long n : discarded)
            timing_.discardedSteps += n;
        lastDiscarded_ = false;
        if (team_.observer()) team_.observer()->discardedPlanned(discarded);
    }
    const long cap = team_.config().planningCap;
    const long k = team_.config().params.planningSteps;
    bool any = false;
    for (std::size_t r = 0; r < shadows_.size(); ++r) {
        budget_[r] = team_.robots()[r].finished ? 0 : std::max(0L, cap - k - plannedSinceDue_[r]);
        open_[r] = budget_[r] > 0;
        any = any || open_[r];
    }
    if (!any) return; // every robot has its cap until the next decision is due
    const auto began = Clock::now();
    for (std::size_t r = 0; r < shadows_.size(); ++r)
        if (open_[r]) shadows_[r].agent = team_.robots()[r].agent; // reuses the shadow's buffers
    timing_.copy.push_back(std::chrono::duration<double>(Clock::now() - began).count());
    for (std::size_t r = 0; r < shadows_.size(); ++r)
        streamsAtStart_[r] = shadows_[r].rng; // a copy of 2.5 kB each, for a recording
    planner_->start(budget_);
    intervalOpen_ = true;
    if (team_.observer()) team_.observer()->shadowsStarted(budget_);
    ++timing_.intervals;
}

GridExecutor& RigTrialSupervisor::mutableTeam() {
    if (planner_) endInterval(false, plannedThisInterval_);
    return team_;
}

bool RigTrialSupervisor::endInterval(bool swap, std::vector<long>& planned) {
    std::fill(planned.begin(), planned.end(), 0);
    if (!intervalOpen_) return false;
    intervalOpen_ = false;
    const auto began = Clock::now();
    const bool parked = planner_->stopWithin(swapBound_);
    stopWait_ += std::chrono::duration<double>(Clock::now() - began).count();
    if (!parked || !swap) {
        ++timing_.discarded;
        lastDiscarded_ = true; // its steps are counted once the thread has parked
        if (team_.observer()) team_.observer()->shadowsDiscarded();
        return false;
    }
    for (std::size_t r = 0; r < shadows_.size(); ++r) {
        if (!open_[r]) continue;
        team_.exchangeAgent(static_cast<int>(r), shadows_[r].agent);
        planned[r] = planner_->planned(static_cast<int>(r));
    }
    ++timing_.swapped;
    if (team_.observer()) team_.observer()->shadowsSwapped(planned);
    return true;
}

bool RigTrialSupervisor::planningNow() const {
    return planner_ && planner_->planning();
}

double RigTrialSupervisor::planningRate(int r) const {
    const std::size_t i = static_cast<std::size_t>(r);
    if (!firstUpdate_ || i >= plannedAtDue_.size()) return 0;
    const double seconds = std::chrono::duration<double>(lastDue_ - *firstUpdate_).count();
    return seconds > 0 ? static_cast<double>(plannedAtDue_[i] - plannedAtStart_[i]) / seconds : 0;
}

void RigTrialSupervisor::takePlanning() {
    endInterval(true, plannedThisInterval_);
    for (std::size_t r = 0; r < plannedSinceDue_.size(); ++r)
        plannedSinceDue_[r] += plannedThisInterval_[r];
}

// The decision is due (every drive of the tick has arrived): the drive's interval is swapped in if
// the thread parks within the bound, else its planning is dropped; then the steps are learned.
void RigTrialSupervisor::closePlanningInterval() {
    if (!planner_) return;
    takePlanning();
    std::fill(plannedSinceDue_.begin(), plannedSinceDue_.end(), 0);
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
    if (!planner_) return;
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
    // The thread's budget for the drive is the cap less all this (resumePlanning: cap - K - ...).
    for (std::size_t r = 0; r < learned.size(); ++r)
        if (learned[r]) plannedSinceDue_[r] += std::max(0L, planned(r) - windowStart_[r] - k);
}

void RigTrialSupervisor::recordRealStep(std::size_t r, long plannedNow) {
    timing_.stepsPerRealStep[r].push_back(plannedNow - windowStart_[r]);
    timing_.stepsAfterLearning[r].push_back(afterLearning_[r]);
    windowOpen_[r] = 0;
}

std::string RigTrialSupervisor::pauseReason() const {
    std::string reason = pauseCauseName(pause_);
    if (pause_ == PauseCause::Placement) {
        for (const std::string& line : misplaced_)
            reason += "; " + line;
        return reason;
    }
    if (pause_ != PauseCause::TrackingLost || lost_.empty()) return reason;
    reason += lost_.size() == 1 ? ": robot " : ": robots ";
    for (std::size_t i = 0; i < lost_.size(); ++i)
        reason += (i ? ", " : "") + std::to_string(lost_[i] + 1);
    return reason;
}

bool RigTrialSupervisor::betweenSteps() const {
    return std::none_of(drives_.begin(), drives_.end(),
                        [](const Drive& d) { return d.active || d.done; });
}

void RigTrialSupervisor::restore(std::string_view checkpoint, const std::string& source,
                                 bool holdUntilPlaced) {
    // The shadows copy agents that are about to be replaced: their interval is dropped.
    if (planner_) {
        endInterval(false, plannedThisInterval_);
        std::fill(plannedSinceDue_.begin(), plannedSinceDue_.end(), 0);
    }
    std::fill(windowOpen_.begin(), windowOpen_.end(), 0); // the steps' windows end here
    restoreCheckpoint(team_, checkpoint, source);         // throws before changing anything
    maze_ = team_.maze(); // the world as the checkpoint has it (with the changes up to it)
    for (auto& d : drives_)
        d = Drive{};
    for (auto& c : controllers_)
        c.reset();
    awaitPlacement_ = holdUntilPlaced;
    placementAfterOutage_ = false;
    outage_ = false;
    misplaced_.clear();
}

std::vector<std::string> RigTrialSupervisor::acceptTrackedCells() {
    if (!awaitPlacement_)
        throw std::invalid_argument("no robot is waiting to be placed: nothing to accept");
    const int n = static_cast<int>(team_.robots().size());
    std::vector<Cell> to(static_cast<std::size_t>(n));
    for (int r = 0; r < n; ++r) {
        const std::optional<Cell> seen = static_cast<std::size_t>(r) < seenCells_.size()
                                             ? seenCells_[static_cast<std::size_t>(r)]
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
    awaitPlacement_ = false;
    placementAfterOutage_ = false;
    misplaced_.clear();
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

void RigTrialSupervisor::setPause(PauseCause cause) {
    if (cause == pause_) return;
    pause_ = cause;
    for (auto& c : controllers_)
        c.reset();
    if (onPauseChanged) onPauseChanged(cause);
}

// The planning thread plans on the shadows only, so an update reads the agents at once. One
// planning interval per real step: it starts at the end of the update that learned the steps (and
// made the K after them), or of the first update (resumePlanning), runs through the decision and
// the drive, and is swapped in by the cycle that sees the last drive arrive, before it learns the
// steps (closePlanningInterval).
std::vector<DriveCommand>
RigTrialSupervisor::update(double now, const std::vector<std::optional<GroundPose>>& poses,
                           bool linkUp) {
    const auto began = Clock::now();
    stopWait_ = 0;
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
        stopWaitBeforeDecision_ = stopWait_ - (decidedAt_ ? stopWaitAtDecision_ : 0);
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
    // Every robot must be seen, parked ones too: an unseen robot may be anywhere.
    lost_.clear();
    for (int r = 0; r < n; ++r)
        if (static_cast<std::size_t>(r) >= poses.size() || !poses[static_cast<std::size_t>(r)])
            lost_.push_back(r);
    const bool tracked = lost_.empty();
    const double side = maze_.cellSide();
    std::vector<Cell> cells(static_cast<std::size_t>(n));
    for (int r = 0; r < n; ++r)
        if (const auto& p = poses.size() > static_cast<std::size_t>(r)
                                ? poses[static_cast<std::size_t>(r)]
                                : std::nullopt)
            cells[static_cast<std::size_t>(r)] = cellAtGround(p->x, p->y, side);
    const auto seenCell = [&](int r) -> std::optional<Cell> {
        if (static_cast<std::size_t>(r) < poses.size() && poses[static_cast<std::size_t>(r)])
            return cells[static_cast<std::size_t>(r)];
        return std::nullopt;
    };
    seenCells_.resize(static_cast<std::size_t>(n));
    for (int r = 0; r < n; ++r)
        seenCells_[static_cast<std::size_t>(r)] = seenCell(r);
    // The end of an outage (the link and every robot back): while the trial waited, a robot may
    // have been moved (carried off, or a restarted simulator put it at its home). Before anything
    // drives on, every robot must stand where its agent believes it is (as after a resume).
    if (outage_ && linkUp && tracked && !emergencyStop_ && !awaitPlacement_ && !finished()) {
        for (int r = 0; r < n; ++r)
            if (!inPlace(r, seenCell(r))) {
                awaitPlacement_ = true;
                placementAfterOutage_ = true;
                break;
            }
    }
    // A resumed trial: the learned tables say where each robot stands; a real robot elsewhere
    // would make every later step wrong, so none drives until all are in place.
    if (awaitPlacement_) {
        misplaced_.clear();
        const auto text = [](Cell c) { return cellText(c); }; // "(row, column)"
        for (int r = 0; r < n; ++r) {
            const Cell want = team_.robots()[static_cast<std::size_t>(r)].agent.position();
            const bool seen =
                static_cast<std::size_t>(r) < poses.size() && poses[static_cast<std::size_t>(r)];
            if (inPlace(r, seenCell(r))) continue;
            misplaced_.push_back("robot " + std::to_string(r + 1) +
                                 (seen ? " is in " + text(cells[static_cast<std::size_t>(r)])
                                       : std::string(" is not seen")) +
                                 "; place it in " + text(want));
        }
        if (misplaced_.empty()) {
            awaitPlacement_ = false;
            placementAfterOutage_ = false;
        }
    }
    causes_.clear();
    if (emergencyStop_) causes_.push_back(PauseCause::EmergencyStop);
    if (operatorPause_) causes_.push_back(PauseCause::OperatorPause);
    if (!linkUp) causes_.push_back(PauseCause::LinkLost);
    if (awaitPlacement_) causes_.push_back(PauseCause::Placement);
    if (!tracked) causes_.push_back(PauseCause::TrackingLost);
    setPause(causes_.empty() ? PauseCause::None : causes_.front());
    outage_ = pause_ == PauseCause::LinkLost || pause_ == PauseCause::TrackingLost ||
              (outage_ && pause_ != PauseCause::None && pause_ != PauseCause::Placement);
    if (pause_ != PauseCause::None || finished()) return commands;

    const bool driving =
        std::any_of(drives_.begin(), drives_.end(), [](const Drive& d) { return d.active; });
    if (!driving && holdBeforeDecision_ && betweenSteps()) return commands; // Stop's end
    if (!driving) {
        if (beforeDecision) beforeDecision(*this);
        decide();
        decidedAt_ = Clock::now();
        stopWaitAtDecision_ = stopWait_;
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
        closePlanningInterval();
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
