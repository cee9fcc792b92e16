// Prioritized sweeping for Dyna-PI (Moore & Atkeson 1993; Peng & Williams 1993): the K planning
// steps back up the states whose evaluation is most out of date (docs/planners.md).
#include "learning/DynaAgent.h"

#include <algorithm>
#include <cmath>

namespace coopdyna {

namespace {

// The states a sweep backs up: the known free cells, and once the leg's target is known the
// unknown ones too (the map counts them as free: the free-space assumption). While the target is
// unknown an unknown cell keeps its value 0, above the step cost's plateau: the pull outwards that
// makes the robot explore (docs/planners.md).
bool plannable(const WorldModel& model, int m, int target) {
    const CellKnowledge k = model.knowledge(m);
    return m != target &&
           (k == CellKnowledge::Free || (target >= 0 && k == CellKnowledge::Unknown));
}

// V(y) as a backup sees it: an unknown cell is worth 0 while the target is unknown (the pull
// outwards), else its own evaluation.
float valueOf(const WorldModel& model, const std::vector<float>& v, int y, int target) {
    return target < 0 && model.knowledge(y) == CellKnowledge::Unknown ? 0.0f : v[y];
}

} // namespace

// --sweep-focus robot: while the target is unknown, a state d cells (Manhattan) from the robot is
// queued with its priority divided by 1 + d / 4. Exploring, every frontier the robot uses up lowers
// the values of the whole region that led to it, and the unfocused queue spends the budget on that
// wave wherever it is largest, while the robot's next decisions read only the states around it
// (docs/planners.md).
float DynaAgent::focus(int x, int target) const {
    if (params_.sweepFocus == SweepFocus::None || target >= 0) return 1.0f;
    const Cell c = shape_.cellAt(x);
    const int d = std::abs(c.row - position_.row) + std::abs(c.col - position_.col);
    return 1.0f / (1.0f + 0.25f * static_cast<float>(d));
}

std::vector<std::pair<int, float>> DynaAgent::sweepEntries() const {
    std::vector<std::pair<int, float>> out;
    out.reserve(sweep_.queued().size());
    for (int x : sweep_.queued())
        out.emplace_back(x, sweep_.priority(x));
    std::sort(out.begin(), out.end());
    return out;
}

bool DynaAgent::setSweepEntries(const std::vector<std::pair<int, float>>& entries) {
    std::vector<char> seen(static_cast<std::size_t>(sweep_.capacity()), 0);
    for (const auto& [x, p] : entries) {
        if (x < 0 || x >= sweep_.capacity() || seen[x] || !std::isfinite(p) || !(p >= 0))
            return false;
        seen[x] = 1;
    }
    sweep_.clear();
    for (const auto& [x, p] : entries)
        sweep_.push(x, p);
    return true;
}

// The evaluations start at the step cost's plateau -c / (1 - gamma), the value of never reaching
// the target: every change the sweeps then make is a rise, which prioritized sweeping carries
// across the map in one ordered pass. From 0, every state would have to be lowered by about c
// per backup, 1 / (1 - gamma) backups each (docs/planners.md, "Why the planning was slow").
void DynaAgent::initPrioritized() {
    sweep_ = SweepQueue(shape_.cellCount());
    if (params_.stepCost <= 0 || params_.gamma >= 1) return;
    const float plateau = static_cast<float>(-params_.stepCost / (1.0 - params_.gamma));
    for (auto& v : values_)
        std::fill(v.begin(), v.end(), plateau);
}

// A full backup of state x over the map's (deterministic) model: every action's TD error
// delta_a = r + gamma V(y_a) - V(x) moves its policy value (w += alpha delta_a, Dyna-PI's policy
// update for each action), then V(x) becomes the policy's expected backup sum_a p{a|x} (r + gamma
// V(y_a)) under eq. (1) — the value the sampled update V += beta delta converges to. Returns the
// change of V(x).
float DynaAgent::sweepState(int x, int target) {
    if (x == target) return 0.0f;
    std::vector<float>& v = values_[static_cast<int>(leg_)];
    const float gamma = static_cast<float>(params_.gamma);
    // The policy step of a backup measures the TD errors in step costs (alpha / c; alpha without a
    // step cost): between neighbouring states values differ by about c, so alpha * delta alone
    // would need hundreds of backups of a state before its policy shows the way
    // (docs/planners.md).
    const float alpha =
        static_cast<float>(params_.stepCost > 0 ? params_.alpha / params_.stepCost : params_.alpha);
    const float limit = static_cast<float>(params_.policyLimit);
    const float cost = -static_cast<float>(params_.stepCost);
    const float old = v[x];
    std::array<float, kActionCount> q{};
    for (Action a : kAllActions) {
        const int y = predict(x, a);
        q[coopdyna::index(a)] = y == target ? 1.0f : cost + gamma * valueOf(model_, v, y, target);
    }
    if (params_.sweepPolicy == SweepPolicy::Values) {
        // The row from the action values: the best action at the limit, each other one alpha / c
        // times how much worse it is, at least 0 (eq. (1) over the action values in step costs,
        // within a spread of the limit; 8 and no floor without a limit). Accumulating TD steps of
        // that size saturates every action whose q is above the stale V(x) at +limit, and the row
        // forgets which of them is best (docs/planners.md).
        const float best = *std::max_element(q.begin(), q.end());
        const float top = std::isfinite(limit) ? limit : 8.0f;
        for (Action a : kAllActions) {
            const float w = policy_.value(x, a);
            const float next = std::max(top - limit, top + alpha * (q[coopdyna::index(a)] - best));
            if (next != w) policy_.set(x, a, next);
        }
    } else {
        for (Action a : kAllActions) {
            const float w = policy_.value(x, a);
            const float next = std::clamp(w + alpha * (q[coopdyna::index(a)] - old), -limit, limit);
            if (next != w) policy_.set(x, a, next);
        }
    }
    if (policy_.fastRow(x)) {
        const auto& e = policy_.weights(x); // e^w of a fast row: no overflow
        float sum = 0, backup = 0;
        for (int a = 0; a < kActionCount; ++a) {
            sum += e[a];
            backup += e[a] * q[a];
        }
        v[x] = backup / sum;
    } else {
        // A slow row (values far apart, or beyond +-80 without a policy limit) keeps no weights
        // (its first is the -1 mark, the others are left from before): eq. (1) in double
        // precision. Using them made V depend on the row's history, not its values, so a run
        // restored from a checkpoint went another way (issue 15, the resume matrix).
        const auto pi = policy_.probabilities(x);
        double backup = 0;
        for (int a = 0; a < kActionCount; ++a)
            backup += pi[a] * q[a];
        v[x] = static_cast<float>(backup);
    }
    return v[x] - old;
}

// After V(x) changed by `change`, every state m from which the map says an action leads into x
// has a backup that is off by up to gamma |change| (for the action into x): it is queued with
// that priority, whatever its policy now prefers (the backup updates every action's value).
void DynaAgent::queuePredecessors(int x, float change, int target) {
    const float p = static_cast<float>(params_.gamma) * std::abs(change);
    if (!(p > static_cast<float>(params_.priorityThreshold))) return;
    bool blocked = false;
    for (Action b : kAllActions) {
        const int m = (*neighbours_)[x][coopdyna::index(b)];
        if (m < 0 || model_.knownObstacle(m)) {
            blocked = true; // x's own move that way stays in x: x depends on itself
            continue;
        }
        if (plannable(model_, m, target)) sweep_.push(m, p * focus(m, target));
    }
    if (blocked && x != target) sweep_.push(x, p * focus(x, target));
}

// The real step's own update (paper's TD rule) has moved V(x); the robot's next decision is taken
// where it stands now, so that state is backed up at once.
void DynaAgent::sweepAfterRealStep(int x, float delta, int target) {
    if (x != target) sweep_.push(x, std::abs(delta));
    queuePredecessors(x, static_cast<float>(params_.beta) * delta, target);
}

void DynaAgent::seedSweepAround(Cell c) {
    if (params_.planner != PlannerKind::Prioritized || !shape_.contains(c)) return;
    const int target = targetIndex();
    const int x = index(c);
    for (Action b : kAllActions) {
        const int m = (*neighbours_)[x][coopdyna::index(b)];
        if (m >= 0 && plannable(model_, m, target))
            sweep_.push(m, focus(m, target)); // a new goal or wall changes their backup outright
    }
}

// A received policy value changed p{.|x}: V(x)'s backup is stale by about the action's TD error.
void DynaAgent::seedSweepAt(int x, Action a) {
    const int target = targetIndex();
    if (x == target) return;
    const float p = std::abs(tdError(x, a, target));
    if (p > static_cast<float>(params_.priorityThreshold)) sweep_.push(x, p);
}

// Every known state whose backup differs from its value, by that difference (after turning
// round: one pass over the map per leg, O(n log n)).
void DynaAgent::seedSweepEverywhere() {
    sweep_.clear();
    const int target = targetIndex();
    const std::vector<float>& v = values_[static_cast<int>(leg_)];
    const float gamma = static_cast<float>(params_.gamma);
    const float cost = -static_cast<float>(params_.stepCost);
    const float threshold = static_cast<float>(params_.priorityThreshold);
    for (int x = 0; x < shape_.cellCount(); ++x) {
        if (!plannable(model_, x, target)) continue;
        const auto pi = policy_.probabilities(x);
        double backup = 0;
        for (Action a : kAllActions) {
            const int y = predict(x, a);
            backup += pi[coopdyna::index(a)] *
                      (y == target ? 1.0f : cost + gamma * valueOf(model_, v, y, target));
        }
        const float p = std::abs(static_cast<float>(backup) - v[x]);
        if (p > threshold) sweep_.push(x, p);
    }
    if (target >= 0) seedSweepAround(shape_.cellAt(target));
}

// The goal has just become known: the forward evaluation so far valued the unknown cells at 0 (the
// pull outwards), which is not the goal's reward; it starts again from the plateau, so that the
// goal's reward spreads as a rise (unknown cells now count as free).
void DynaAgent::sweepGoalKnown() {
    if (params_.planner != PlannerKind::Prioritized) return;
    auto& v = values_[static_cast<int>(Leg::Forward)];
    if (params_.stepCost > 0 && params_.gamma < 1)
        std::fill(v.begin(), v.end(),
                  static_cast<float>(-params_.stepCost / (1.0 - params_.gamma)));
    if (leg_ == Leg::Forward) seedSweepEverywhere();
}

// The K hypothetical steps: first the state the robot stands in (its next decision), then the
// states with the highest priority; each popped state gets one full backup, and its predecessors
// are queued by the size of the change. A full backup updates all four actions, so it counts as
// four of the K steps (K = 100: 25 backups). An empty queue ends the planning early: every backup
// is then within the threshold of its value, and there is nothing to learn from the model.
void DynaAgent::planPrioritized(Random& /*rng*/, int steps) {
    const int target = targetIndex();
    int k = 0;
    if (steps > 0) {
        const int here = index(position_);
        queuePredecessors(here, sweepState(here, target), target);
        k += kActionCount;
    }
    for (; k < steps; k += kActionCount) {
        int x = 0;
        if (!sweep_.pop(x)) break;
        queuePredecessors(x, sweepState(x, target), target);
    }
}

} // namespace coopdyna
