#include "experiment/GridExecutor.h"

#include "grid/MazeChange.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace coopdyna {

GridExecutor::GridExecutor(const Maze& maze, const ExperimentConfig& config, int run)
    : maze_(maze), config_(config), run_(run),
      resolver_(makeDeadlockResolver(config.deadlock, config.deadlockEvents)) {
    if (config_.params.autoGamma) config_.params.gamma = autoDiscount(maze_.rows(), maze_.cols());
    config_.params.freeSpace = freeSpaceFor(config_);
    const std::vector<Cell> homes = robotHomes(maze_, config_.robots);
    if (static_cast<int>(homes.size()) != config_.robots)
        throw std::invalid_argument("the maze has no room for " + std::to_string(config_.robots) +
                                    " robots");
    const std::uint64_t seed = runSeed(config_.seed, run);
    const auto neighbours = DynaAgent::neighbourTable(maze_.shape()); // one table for the team
    for (int r = 0; r < config_.robots; ++r)
        robots_.push_back(RobotRun{
            DynaAgent(maze_.shape(), homes[r], config_.params, config_.symmetric(), neighbours),
            Random(mixSeed(seed, 100 + r))});
    channel_ = std::make_unique<LossyTeamChannel>(config_.robots, config_.loss, config_.noise,
                                                  mixSeed(seed, 1));
    for (std::size_t i = 0; i < config_.changes.size(); ++i)
        if (auto problem = fixedProblem(config_.changes[i].maze))
            throw std::invalid_argument("change " + std::to_string(i + 1) + " (step " +
                                        std::to_string(config_.changes[i].step) +
                                        (config_.changes[i].source.empty()
                                             ? std::string()
                                             : ", " + config_.changes[i].source) +
                                        "): " + *problem);
}

bool GridExecutor::finished() const {
    if (config_.stepBudget > 0 && realSteps_ >= config_.stepBudget) return true;
    return std::all_of(robots_.begin(), robots_.end(),
                       [](const RobotRun& r) { return r.finished; });
}

std::optional<std::string> GridExecutor::fixedProblem(const Maze& next) const {
    if (next.rows() != maze_.rows() || next.cols() != maze_.cols())
        return "the new maze is " + std::to_string(next.rows()) + " x " +
               std::to_string(next.cols()) + ", this run's is " + std::to_string(maze_.rows()) +
               " x " + std::to_string(maze_.cols());
    if (next.isObstacle(next.goal()))
        return "the goal " + cellText(next.goal()) + " is an obstacle in the new maze";
    for (std::size_t r = 0; r < robots_.size(); ++r) {
        const Cell home = robots_[r].agent.home();
        if (next.isObstacle(home))
            return "robot " + std::to_string(r + 1) + "'s home " + cellText(home) +
                   " would be an obstacle";
        if (next.goal() == home)
            return "the goal " + cellText(home) + " would be robot " + std::to_string(r + 1) +
                   "'s home";
    }
    if (next.goal() != maze_.goal() && next.isObstacle(maze_.goal()))
        return "the goal moves from " + cellText(maze_.goal()) +
               ", which cannot become an obstacle in the same change (the robots hold it for the "
               "goal until they find it gone): move the goal first, then add the obstacle";
    return std::nullopt;
}

std::optional<std::string> GridExecutor::changeProblem(const Maze& next) const {
    if (auto problem = fixedProblem(next)) return problem;
    for (std::size_t r = 0; r < robots_.size(); ++r) {
        if (robots_[r].finished) continue; // it has left the arena
        const Cell at = robots_[r].agent.position();
        if (next.isObstacle(at))
            return "robot " + std::to_string(r + 1) + " stands on " + cellText(at) +
                   ", which the new maze makes an obstacle";
    }
    return std::nullopt;
}

void GridExecutor::changeMaze(const Maze& next) {
    if (auto problem = changeProblem(next)) throw std::invalid_argument(*problem);
    // Only what an edit during a run changes: the obstacles and the goal (the name, the cell side
    // and the marked homes stay the session's, as a checkpoint's world line restores them).
    for (int i = 0; i < maze_.shape().cellCount(); ++i) {
        const Cell c = maze_.shape().cellAt(i);
        maze_.setObstacle(c, next.isObstacle(c));
    }
    maze_.setGoal(next.goal());
    mazeChanged_ = true;
    if (observer_ && !applyingScripted_) observer_->mazeChanged(*this);
}

// A due change waits for a decision at which no robot stands where it puts an obstacle.
void GridExecutor::applyDueChanges() {
    while (changesApplied_ < config_.changes.size() &&
           config_.changes[changesApplied_].step <= realSteps_) {
        const WorldChange& change = config_.changes[changesApplied_];
        if (changeProblem(change.maze)) return;
        applyingScripted_ = true;
        changeMaze(change.maze);
        applyingScripted_ = false;
        ++changesApplied_;
        if (onChange) onChange(changesApplied_ - 1, realSteps_);
    }
}

void GridExecutor::runToEnd() {
    while (!finished())
        tick();
}

void GridExecutor::tick() {
    if (config_.planning == PlanningMode::Auto)
        throw std::logic_error("planning auto needs the rig: the grid executor's ticks take no "
                               "time to plan in");
    // A finished robot has left the arena: the scene is the maze itself.
    const std::vector<TeamMove> moves = decide(maze_);
    for (int r = 0; r < static_cast<int>(robots_.size()); ++r)
        if (!robots_[r].finished) apply(r, moves[r]);
}

std::vector<TeamMove> GridExecutor::decide(const Maze& scene) {
    applyDueChanges();
    ++ticks_;
    const int n = static_cast<int>(robots_.size());
    std::vector<RobotSituation> situations(n);
    for (int r = 0; r < n; ++r) {
        RobotRun& robot = robots_[r];
        if (robot.finished) {
            situations[r].present = false; // not a robot the rule moves
            continue;
        }
        const Action choice = robot.agent.chooseAction(robot.rng);
        situations[r] = situationOf(robot.agent, choice, robot.legSteps, robot.rng);
    }
    std::vector<TeamMove> moves = resolver_->resolve(situations, scene);
    // Counted the same under every rule: the paper's two kinds of deadlock among the draws.
    const std::vector<bool> paper = findPaperDeadlocks(situations, scene);
    for (int r = 0; r < n; ++r)
        moves[r].deadlock = paper[r];
    if (observer_) observer_->decided(*this, moves);
    return moves;
}

void GridExecutor::apply(int r, const TeamMove& d) {
    RobotRun& robot = robots_[r];
    const Cell from = robot.agent.position();
    const Leg leg = robot.agent.leg();
    ++realSteps_;
    ++robot.legSteps;
    if (d.deadlock) ++robot.legDeadlocks;
    if (d.forced) ++robot.legForced;
    RealStepReport report;
    const int planningSteps =
        config_.planning == PlanningMode::Auto ? 0 : config_.params.planningSteps;
    if (d.action) {
        const Cell to = neighbour(from, *d.action);
        const bool enteredGoal = d.outcome == StepOutcome::Moved && to == maze_.goal();
        report = robot.agent.realStep(*d.action, d.outcome, enteredGoal, !d.forced, robot.rng,
                                      planningSteps);
    } else {
        robot.agent.plan(robot.rng, planningSteps); // waiting: planning goes on
        report.leg = leg;
    }
    if (onTrace) {
        const Cell to = d.outcome == StepOutcome::Moved ? neighbour(from, *d.action) : from;
        onTrace(TraceRecord{run_, ticks_, r + 1, from, d.action, to, d.forced});
    }
    delivered_.clear();
    const auto agentOf = [this](int i) -> DynaAgent& {
        return robots_[static_cast<std::size_t>(i)].agent;
    };
    if (config_.mode == ExperimentMode::Cooperative) {
        if (observer_)
            shareRealStep(*channel_, r, report, static_cast<int>(robots_.size()), agentOf,
                          [this](int receiver, const TeamPayload& p) {
                              delivered_.push_back({receiver, p});
                          });
        else
            shareRealStep(*channel_, r, report, static_cast<int>(robots_.size()), agentOf);
    }
    if (observer_) observer_->learned(*this, r, d, report, delivered_);
    if (report.legEnded)
        endLeg(r, leg, false);
    else if (robot.legSteps >= config_.maxSteps)
        endLeg(r, leg, true);
}

long GridExecutor::plan(int r, const std::atomic<bool>& stop, long minSteps, long maxSteps) {
    RobotRun& robot = robots_[static_cast<std::size_t>(r)];
    const long steps = robot.agent.planUntil(robot.rng, stop, minSteps, maxSteps);
    if (observer_) observer_->planned(*this, r, minSteps, maxSteps, steps);
    return steps;
}

void GridExecutor::relocate(const std::vector<Cell>& cells) {
    if (cells.size() != robots_.size()) throw std::invalid_argument("relocate: one cell per robot");
    for (std::size_t r = 0; r < cells.size(); ++r) {
        const std::string who = "robot " + std::to_string(r + 1);
        if (!maze_.contains(cells[r]) || maze_.isObstacle(cells[r]))
            throw std::invalid_argument(who + " is seen in " + cellText(cells[r]) +
                                        ", which is not a free cell of the maze");
        for (std::size_t o = 0; o < r; ++o)
            if (cells[o] == cells[r])
                throw std::invalid_argument("robots " + std::to_string(o + 1) + " and " +
                                            std::to_string(r + 1) + " are both seen in " +
                                            cellText(cells[r]));
    }
    for (std::size_t r = 0; r < cells.size(); ++r) {
        robots_[r].agent.setPosition(cells[r]);
        robots_[r].agent.mutableModel().markFree(cells[r]);
    }
}

void GridExecutor::exchangeAgent(int r, DynaAgent& other) {
    std::swap(robots_[static_cast<std::size_t>(r)].agent, other);
}

void GridExecutor::endLeg(int r, Leg leg, bool capped) {
    RobotRun& robot = robots_[r];
    if (onLegEnded)
        onLegEnded(LegRecord{run_, r + 1, robot.trial, leg, robot.legSteps, robot.legDeadlocks,
                             robot.legForced, capped});
    robot.legSteps = 0;
    robot.legDeadlocks = 0;
    robot.legForced = 0;
    const bool trialDone = !config_.symmetric() || leg == Leg::Back;
    if (trialDone) ++robot.trial;
    if (capped || robot.trial > config_.trials) robot.finished = true; // it leaves the arena
}

} // namespace coopdyna
