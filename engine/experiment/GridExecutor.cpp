#include "experiment/GridExecutor.h"

#include <algorithm>
#include <stdexcept>

namespace coopdyna {

GridExecutor::GridExecutor(const Maze& maze, const ExperimentConfig& config, int run)
    : maze_(maze), config_(config), run_(run), worldRng_(mixSeed(runSeed(config.seed, run), 0)) {
    const std::vector<Cell> homes = robotHomes(maze_, config_.robots);
    if (static_cast<int>(homes.size()) != config_.robots)
        throw std::invalid_argument("the maze has no room for " + std::to_string(config_.robots) +
                                    " robots");
    const std::uint64_t seed = runSeed(config_.seed, run);
    for (int r = 0; r < config_.robots; ++r)
        robots_.push_back(RobotRun{DynaAgent(maze_.shape(), homes[r], config_.params, config_.symmetric()),
                                   Random(mixSeed(seed, 100 + r))});
    channel_ = std::make_unique<LossyTeamChannel>(config_.robots, config_.loss, config_.noise,
                                                  mixSeed(seed, 1));
}

bool GridExecutor::finished() const {
    return std::all_of(robots_.begin(), robots_.end(), [](const RobotRun& r) { return r.finished; });
}

void GridExecutor::runToEnd() {
    while (!finished()) tick();
}

void GridExecutor::tick() {
    ++ticks_;
    const int n = static_cast<int>(robots_.size());
    std::vector<Decision> decisions(n);
    for (int r = 0; r < n; ++r) {
        if (robots_[r].finished) continue;
        const Action a = robots_[r].agent.chooseAction(robots_[r].rng);
        decisions[r].action = a;
        // Section 3.2: the robot looks only at the cell in its direction of movement.
        decisions[r].outcome = maze_.isObstacle(neighbour(robots_[r].agent.position(), a))
                                   ? StepOutcome::BlockedByObstacle
                                   : StepOutcome::Moved;
    }
    resolve(decisions);
    for (int r = 0; r < n; ++r)
        if (!robots_[r].finished) apply(r, decisions[r]);
}

bool GridExecutor::occupiedAfter(Cell c, int self, const std::vector<Decision>& decisions) const {
    for (int r = 0; r < static_cast<int>(robots_.size()); ++r) {
        if (r == self || robots_[r].finished) continue;
        const Cell at = robots_[r].agent.position();
        const bool moves = decisions[r].outcome == StepOutcome::Moved && decisions[r].action;
        if ((moves ? neighbour(at, *decisions[r].action) : at) == c) return true;
    }
    return false;
}

// Marks the robots whose planned moves conflict (section 2.4: two or more preparing a step into the
// same cell, two face to face planning to swap, or a step into a cell whose robot stays) and lets
// the deadlock rule decide for them.
void GridExecutor::resolve(std::vector<Decision>& d) {
    const int n = static_cast<int>(robots_.size());
    auto moving = [&](int r) {
        return !robots_[r].finished && d[r].outcome == StepOutcome::Moved && !d[r].deadlock;
    };
    auto dest = [&](int r) { return neighbour(robots_[r].agent.position(), *d[r].action); };
    bool changed = true;
    while (changed) {
        changed = false;
        for (int i = 0; i < n; ++i) {
            if (!moving(i)) continue;
            for (int j = 0; j < n; ++j) {
                if (j == i || robots_[j].finished) continue;
                const Cell pj = robots_[j].agent.position();
                const bool sameTarget = moving(j) && dest(j) == dest(i);
                const bool swap = moving(j) && dest(i) == pj && dest(j) == robots_[i].agent.position();
                const bool intoStayer = !moving(j) && dest(i) == pj;
                if (sameTarget || swap || intoStayer) {
                    d[i].deadlock = true;
                    if (sameTarget || swap) d[j].deadlock = true;
                    changed = true;
                    break;
                }
            }
        }
        // A closed chain of robots each stepping into the next one's cell cannot start moving.
        for (int i = 0; i < n && !changed; ++i) {
            if (!moving(i)) continue;
            int k = i;
            for (int hops = 0; hops < n; ++hops) {
                int next = -1;
                for (int j = 0; j < n; ++j)
                    if (j != k && moving(j) && robots_[j].agent.position() == dest(k)) next = j;
                if (next < 0) break;
                if (next == i) {
                    for (int m = i;;) {
                        d[m].deadlock = true;
                        int following = -1;
                        for (int j = 0; j < n; ++j)
                            if (j != m && robots_[j].agent.position() == dest(m)) following = j;
                        m = following;
                        if (m == i || m < 0) break;
                    }
                    changed = true;
                    break;
                }
                k = next;
            }
        }
    }
    std::vector<int> involved;
    for (int r = 0; r < n; ++r)
        if (d[r].deadlock) involved.push_back(r);
    if (!involved.empty()) resolveRandom(d, involved);
}

// The paper's rule (section 2.4): each robot involved draws an action uniformly from those its map
// allows and takes it if it is executable, without learning from it.
void GridExecutor::resolveRandom(std::vector<Decision>& d, const std::vector<int>& involved) {
    for (int r : involved) {
        d[r].outcome = StepOutcome::Stayed;
        d[r].forced = true;
        d[r].action.reset();
    }
    for (int r : involved) {
        const DynaAgent& agent = robots_[r].agent;
        std::vector<Action> available;
        for (Action a : kAllActions)
            if (!agent.model().blocks(neighbour(agent.position(), a))) available.push_back(a);
        if (available.empty()) continue;
        const Action a = available[robots_[r].rng.below(static_cast<std::uint32_t>(available.size()))];
        const Cell to = neighbour(agent.position(), a);
        d[r].action = a;
        if (maze_.isObstacle(to))
            d[r].outcome = StepOutcome::BlockedByObstacle;
        else if (!occupiedAfter(to, r, d))
            d[r].outcome = StepOutcome::Moved;
    }
}

void GridExecutor::apply(int r, const Decision& d) {
    RobotRun& robot = robots_[r];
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
        robot.agent.plan(robot.rng, config_.params.planningSteps); // waiting: planning goes on
        report.leg = leg;
    }
    if (onTrace) {
        const Cell to = d.outcome == StepOutcome::Moved ? neighbour(from, *d.action) : from;
        onTrace(TraceRecord{run_, ticks_, r + 1, from, d.action, to, d.forced});
    }
    if (config_.mode == ExperimentMode::Cooperative) {
        if (report.discoveredObstacle) channel_->broadcast({r, ObstacleMessage{*report.discoveredObstacle}});
        if (report.discoveredGoal) channel_->broadcast({r, GoalMessage{*report.discoveredGoal}});
        if (report.shared) channel_->broadcast({r, *report.shared});
        for (int other = 0; other < static_cast<int>(robots_.size()); ++other)
            for (const TeamPayload& p : channel_->take(other)) receive(robots_[other].agent, p);
    }
    if (report.legEnded)
        endLeg(r, leg, false);
    else if (robot.legSteps >= config_.maxSteps)
        endLeg(r, leg, true);
}

void GridExecutor::endLeg(int r, Leg leg, bool capped) {
    RobotRun& robot = robots_[r];
    if (onLegEnded)
        onLegEnded(LegRecord{run_, r + 1, robot.trial, leg, robot.legSteps, robot.legDeadlocks, capped});
    robot.legSteps = 0;
    robot.legDeadlocks = 0;
    const bool trialDone = !config_.symmetric() || leg == Leg::Back;
    if (trialDone) ++robot.trial;
    if (capped || robot.trial > config_.trials) robot.finished = true; // it leaves the arena
}

} // namespace coopdyna
