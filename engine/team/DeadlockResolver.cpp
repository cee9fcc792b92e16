#include "team/DeadlockResolver.h"

#include "experiment/ExperimentConfig.h"
#include "team/YieldDeadlockRule.h"

namespace coopdyna {

RobotSituation situationOf(const DynaAgent& agent, Action choice, long sinceTarget, Random& rng) {
    RobotSituation s;
    s.position = agent.position();
    s.choice = choice;
    s.model = &agent.model();
    s.policy = &agent.policy();
    s.target = agent.target();
    s.sinceTarget = sinceTarget;
    s.rng = &rng;
    return s;
}

std::vector<TeamMove> chosenMoves(const std::vector<RobotSituation>& robots, const Maze& arena) {
    std::vector<TeamMove> moves(robots.size());
    for (std::size_t r = 0; r < robots.size(); ++r) {
        if (!robots[r].present) continue;
        moves[r].action = robots[r].choice;
        // Section 3.2: the robot looks only at the cell in its direction of movement.
        moves[r].outcome = arena.isObstacle(neighbour(robots[r].position, robots[r].choice))
                               ? StepOutcome::BlockedByObstacle
                               : StepOutcome::Moved;
    }
    return moves;
}

std::vector<bool> findDeadlocks(const std::vector<RobotSituation>& robots, const Maze& arena) {
    const int n = static_cast<int>(robots.size());
    const std::vector<TeamMove> d = chosenMoves(robots, arena);
    std::vector<bool> flagged(n, false);
    auto moving = [&](int r) {
        return robots[r].present && d[r].outcome == StepOutcome::Moved && !flagged[r];
    };
    auto dest = [&](int r) { return neighbour(robots[r].position, robots[r].choice); };
    bool changed = true;
    while (changed) {
        changed = false;
        for (int i = 0; i < n; ++i) {
            if (!moving(i)) continue;
            for (int j = 0; j < n; ++j) {
                if (j == i || !robots[j].present) continue;
                const Cell pj = robots[j].position;
                const bool sameTarget = moving(j) && dest(j) == dest(i);
                const bool swap = moving(j) && dest(i) == pj && dest(j) == robots[i].position;
                const bool intoStayer = !moving(j) && dest(i) == pj;
                if (sameTarget || swap || intoStayer) {
                    flagged[i] = true;
                    if (sameTarget || swap) flagged[j] = true;
                    changed = true;
                    break;
                }
            }
        }
        // A closed chain of robots each stepping into the next one's cell cannot start moving
        // (the robots sense only the robot ahead, which has not left yet).
        for (int i = 0; i < n && !changed; ++i) {
            if (!moving(i)) continue;
            int k = i;
            for (int hops = 0; hops < n; ++hops) {
                int next = -1;
                for (int j = 0; j < n; ++j)
                    if (j != k && moving(j) && robots[j].position == dest(k)) next = j;
                if (next < 0) break;
                if (next == i) {
                    for (int m = i;;) {
                        flagged[m] = true;
                        int following = -1;
                        for (int j = 0; j < n; ++j)
                            if (j != m && robots[j].present && robots[j].position == dest(m))
                                following = j;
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
    return flagged;
}

std::vector<TeamMove> RandomDeadlockRule::resolve(const std::vector<RobotSituation>& robots,
                                                  const Maze& arena) {
    const int n = static_cast<int>(robots.size());
    std::vector<TeamMove> d = chosenMoves(robots, arena);
    const std::vector<bool> flagged = findDeadlocks(robots, arena);
    for (int r = 0; r < n; ++r) {
        if (!flagged[r]) continue;
        d[r] = TeamMove{std::nullopt, StepOutcome::Stayed, true, true};
    }
    // Where a robot is after this step, given the moves decided so far.
    auto occupiedAfter = [&](Cell c, int self) {
        for (int r = 0; r < n; ++r) {
            if (r == self || !robots[r].present) continue;
            const bool moves = d[r].outcome == StepOutcome::Moved && d[r].action;
            if ((moves ? neighbour(robots[r].position, *d[r].action) : robots[r].position) == c)
                return true;
        }
        return false;
    };
    for (int r = 0; r < n; ++r) {
        if (!flagged[r]) continue;
        const RobotSituation& s = robots[r];
        std::vector<Action> available;
        for (Action a : kAllActions)
            if (!s.model->blocks(neighbour(s.position, a))) available.push_back(a);
        if (available.empty()) continue;
        const Action a = available[s.rng->below(static_cast<std::uint32_t>(available.size()))];
        const Cell to = neighbour(s.position, a);
        d[r].action = a;
        if (arena.isObstacle(to)) {
            d[r].outcome = StepOutcome::BlockedByObstacle;
        } else if (!occupiedAfter(to, r)) {
            // No swap either: a robot that moves into `to` from there would pass through this one.
            bool swap = false;
            for (int q = 0; q < n; ++q)
                if (q != r && robots[q].present && robots[q].position == to &&
                    d[q].outcome == StepOutcome::Moved && d[q].action &&
                    neighbour(to, *d[q].action) == s.position)
                    swap = true;
            if (!swap) d[r].outcome = StepOutcome::Moved;
        }
    }
    return d; // a forced robot whose draw was not executable keeps it as its attempt (Stayed)
}

std::unique_ptr<DeadlockResolver> makeDeadlockResolver(DeadlockRule rule) {
    if (rule == DeadlockRule::Random) return std::make_unique<RandomDeadlockRule>();
    return std::make_unique<YieldDeadlockRule>();
}

} // namespace coopdyna
