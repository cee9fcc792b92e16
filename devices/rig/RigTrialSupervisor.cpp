#include "rig/RigTrialSupervisor.h"

#include <algorithm>
#include <stdexcept>

namespace coopdyna::rig {

const char* pauseCauseName(PauseCause cause) {
    switch (cause) {
    case PauseCause::None:
        return "running";
    case PauseCause::EmergencyStop:
        return "emergency stop";
    case PauseCause::LinkLost:
        return "radio link lost";
    case PauseCause::TrackingLost:
        return "tracking lost";
    }
    return "?";
}

RigTrialSupervisor::RigTrialSupervisor(const Maze& maze, const ExperimentConfig& config,
                                       ControllerParameters control, int run)
    : maze_(maze), config_(config), run_(run), resolver_(makeDeadlockResolver(config.deadlock)) {
    if (!config_.symmetric())
        throw std::invalid_argument("the rig runs the symmetric or cooperative mode: classic Dyna "
                                    "puts the robot back home after each trip");
    if (auto problem = validate(config_)) throw std::invalid_argument(*problem);
    if (auto problem = validate(control)) throw std::invalid_argument(*problem);
    homes_ = robotHomes(maze_, config_.robots);
    if (static_cast<int>(homes_.size()) != config_.robots)
        throw std::invalid_argument("the maze has no room for " + std::to_string(config_.robots) +
                                    " robots");
    // The same seeds as GridExecutor, so a rig run and a grid run of one seed start alike.
    const std::uint64_t seed = runSeed(config_.seed, run);
    const auto neighbours = DynaAgent::neighbourTable(maze_.shape()); // one table for the team
    for (int r = 0; r < config_.robots; ++r)
        robots_.push_back(RobotRun{DynaAgent(maze_.shape(), homes_[static_cast<std::size_t>(r)],
                                             config_.params, true, neighbours),
                                   Random(mixSeed(seed, 100 + r))});
    channel_ = std::make_unique<LossyTeamChannel>(config_.robots, config_.loss, config_.noise,
                                                  mixSeed(seed, 1));
    controllers_.assign(static_cast<std::size_t>(config_.robots),
                        PositionHeadingController(control));
    drives_.resize(static_cast<std::size_t>(config_.robots));
}

bool RigTrialSupervisor::finished() const {
    return std::all_of(robots_.begin(), robots_.end(),
                       [](const RobotRun& r) { return r.finished; });
}

std::string RigTrialSupervisor::pauseReason() const {
    std::string reason = pauseCauseName(pause_);
    if (pause_ != PauseCause::TrackingLost || lost_.empty()) return reason;
    reason += lost_.size() == 1 ? ": robot " : ": robots ";
    for (std::size_t i = 0; i < lost_.size(); ++i) reason += (i ? ", " : "") + std::to_string(lost_[i] + 1);
    return reason;
}

void RigTrialSupervisor::setPause(PauseCause cause) {
    if (cause == pause_) return;
    pause_ = cause;
    for (auto& c : controllers_)
        c.reset();
    if (onPauseChanged) onPauseChanged(cause);
}

std::vector<DriveCommand>
RigTrialSupervisor::update(double now, const std::vector<std::optional<GroundPose>>& poses,
                           bool linkUp) {
    const int n = static_cast<int>(robots_.size());
    std::vector<DriveCommand> commands(static_cast<std::size_t>(n), DriveCommand::stop());
    const double dt = lastUpdate_ < 0 ? 0.0 : now - lastUpdate_;
    lastUpdate_ = now;
    // Every robot must be seen, parked ones too: an unseen robot may be anywhere.
    lost_.clear();
    for (int r = 0; r < n; ++r)
        if (static_cast<std::size_t>(r) >= poses.size() || !poses[static_cast<std::size_t>(r)]) lost_.push_back(r);
    const bool tracked = lost_.empty();
    setPause(emergencyStop_ ? PauseCause::EmergencyStop
             : !linkUp      ? PauseCause::LinkLost
             : !tracked     ? PauseCause::TrackingLost
                            : PauseCause::None);
    if (pause_ != PauseCause::None || finished()) return commands;

    const double side = maze_.cellSide();
    std::vector<Cell> cells(static_cast<std::size_t>(n));
    for (int r = 0; r < n; ++r) {
        const GroundPose& p = *poses[static_cast<std::size_t>(r)];
        cells[static_cast<std::size_t>(r)] = cellAtGround(p.x, p.y, side);
    }

    const bool driving =
        std::any_of(drives_.begin(), drives_.end(), [](const Drive& d) { return d.active; });
    if (!driving) decide();

    for (int r = 0; r < n; ++r) {
        Drive& drive = drives_[static_cast<std::size_t>(r)];
        if (!drive.active) continue;
        const GroundPose& pose = *poses[static_cast<std::size_t>(r)];
        PositionHeadingController& controller = controllers_[static_cast<std::size_t>(r)];
        const GroundPose target = cellCentre(drive.target, side);
        if (controller.arrived(pose, target)) {
            // Arrival within the radius is the end of the real step (section 3.4).
            drive.active = false;
            controller.reset();
            apply(r, drive.move);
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
    return commands;
}

// One synchronous decision for every robot still learning, as in GridExecutor::tick(): each draws
// from eq. (1) and looks only at the cell ahead (section 3.2); the team's deadlock resolver settles
// clashes. A parked robot is part of the scene: its cell counts as an obstacle (docs/rig.md,
// "parking"). Robots that do not move finish their step at once, the others start a drive.
void RigTrialSupervisor::decide() {
    ++ticks_;
    const int n = static_cast<int>(robots_.size());
    Maze scene = maze_;
    for (const RobotRun& robot : robots_)
        if (robot.finished) scene.setObstacle(robot.agent.position(), true);
    std::vector<RobotSituation> situations(static_cast<std::size_t>(n));
    for (int r = 0; r < n; ++r) {
        RobotRun& robot = robots_[static_cast<std::size_t>(r)];
        if (robot.finished) {
            situations[static_cast<std::size_t>(r)].present = false; // in the scene as an obstacle
            continue;
        }
        const Action choice = robot.agent.chooseAction(robot.rng);
        situations[static_cast<std::size_t>(r)] =
            situationOf(robot.agent, choice, robot.legSteps, robot.rng);
    }
    const std::vector<TeamMove> moves = resolver_->resolve(situations, scene);
    for (int r = 0; r < n; ++r) {
        RobotRun& robot = robots_[static_cast<std::size_t>(r)];
        if (robot.finished) continue;
        const TeamMove& m = moves[static_cast<std::size_t>(r)];
        if (m.outcome == StepOutcome::Moved && m.action) {
            drives_[static_cast<std::size_t>(r)] = {true, m,
                                                    neighbour(robot.agent.position(), *m.action)};
            controllers_[static_cast<std::size_t>(r)].reset();
        } else {
            apply(r, m);
        }
    }
}

// The end of a real step: the same book-keeping as GridExecutor::apply().
void RigTrialSupervisor::apply(int r, const TeamMove& d) {
    RobotRun& robot = robots_[static_cast<std::size_t>(r)];
    const Cell from = robot.agent.position();
    const Leg leg = robot.agent.leg();
    ++robot.legSteps;
    if (d.deadlock) ++robot.legDeadlocks;
    RealStepReport report;
    if (d.action) {
        const Cell to = neighbour(from, *d.action);
        const bool enteredGoal = d.outcome == StepOutcome::Moved && to == maze_.goal();
        report = robot.agent.realStep(*d.action, d.outcome, enteredGoal, !d.forced, robot.rng);
    } else {
        robot.agent.plan(robot.rng, config_.params.planningSteps);
        report.leg = leg;
    }
    if (onTrace) {
        const Cell to = d.outcome == StepOutcome::Moved ? neighbour(from, *d.action) : from;
        onTrace(TraceRecord{run_, ticks_, r + 1, from, d.action, to, d.forced});
    }
    if (config_.mode == ExperimentMode::Cooperative)
        shareRealStep(*channel_, r, report, static_cast<int>(robots_.size()),
                      [this](int i) -> DynaAgent& { return robots_[static_cast<std::size_t>(i)].agent; });
    if (report.legEnded)
        endLeg(r, leg, false);
    else if (robot.legSteps >= config_.maxSteps)
        endLeg(r, leg, true);
}

void RigTrialSupervisor::endLeg(int r, Leg leg, bool capped) {
    RobotRun& robot = robots_[static_cast<std::size_t>(r)];
    if (onLegEnded)
        onLegEnded(
            LegRecord{run_, r + 1, robot.trial, leg, robot.legSteps, robot.legDeadlocks, capped});
    robot.legSteps = 0;
    robot.legDeadlocks = 0;
    if (leg == Leg::Back) ++robot.trial;
    // Symmetric legs end at home, so a robot whose trials are done is already parked there; a
    // capped robot stays where it is, stopped, and the others see it as a robot ahead.
    if (capped || robot.trial > config_.trials) robot.finished = true;
}

} // namespace coopdyna::rig
