#include "learning/DynaAgent.h"

#include <algorithm>

namespace coopdyna {

const char* plannerName(PlannerKind kind) {
    switch (kind) {
    case PlannerKind::DynaPi:
        return "dyna-pi";
    case PlannerKind::DynaQ:
        return "dyna-q";
    case PlannerKind::Prioritized:
        return "prioritized";
    }
    return "?";
}

std::optional<PlannerKind> plannerFromName(const std::string& name) {
    for (auto k : {PlannerKind::DynaPi, PlannerKind::DynaQ, PlannerKind::Prioritized})
        if (name == plannerName(k)) return k;
    return std::nullopt;
}

const char* sweepPolicyName(SweepPolicy rule) {
    return rule == SweepPolicy::Td ? "td" : "values";
}

const char* sweepFocusName(SweepFocus rule) {
    return rule == SweepFocus::Robot ? "robot" : "none";
}

std::optional<SweepFocus> sweepFocusFromName(const std::string& name) {
    if (name == "none") return SweepFocus::None;
    if (name == "robot") return SweepFocus::Robot;
    return std::nullopt;
}

std::optional<SweepPolicy> sweepPolicyFromName(const std::string& name) {
    if (name == "values") return SweepPolicy::Values;
    if (name == "td") return SweepPolicy::Td;
    return std::nullopt;
}

const char* sharingRuleName(SharingRule rule) {
    return rule == SharingRule::Paper ? "paper" : "oriented";
}

std::optional<SharingRule> sharingRuleFromName(const std::string& name) {
    if (name == "paper") return SharingRule::Paper;
    if (name == "oriented") return SharingRule::Oriented;
    return std::nullopt;
}

std::shared_ptr<const DynaAgent::NeighbourTable> DynaAgent::neighbourTable(GridShape shape) {
    auto table = std::make_shared<NeighbourTable>(shape.cellCount());
    for (int i = 0; i < shape.cellCount(); ++i)
        for (Action a : kAllActions) {
            const Cell n = neighbour(shape.cellAt(i), a);
            (*table)[i][coopdyna::index(a)] = shape.contains(n) ? shape.indexOf(n) : -1;
        }
    return table;
}

DynaAgent::DynaAgent(GridShape shape, Cell home, DynaParameters params, bool symmetric,
                     std::shared_ptr<const NeighbourTable> neighbours)
    : shape_(shape), params_(params), symmetric_(symmetric),
      neighbours_(neighbours && static_cast<int>(neighbours->size()) == shape.cellCount()
                      ? std::move(neighbours)
                      : neighbourTable(shape)),
      model_(shape, home), policy_(shape), values_{std::vector<float>(shape.cellCount(), 0.0f),
                                                   std::vector<float>(shape.cellCount(), 0.0f)},
      position_(home), decisionLeg_(shape.cellCount(), 0), decisionCount_(shape.cellCount(), 0) {
    if (params_.planner == PlannerKind::Prioritized) initPrioritized();
}

Action DynaAgent::chooseAction(Random& rng) const {
    const int x = index(position_);
    if (params_.planner != PlannerKind::DynaQ) return policy_.choose(x, rng, decisionTemperature());
    if (rng.uniform() < params_.epsilon) return kAllActions[rng.below(kActionCount)];
    const auto& q = policy_.row(x);
    const float best = *std::max_element(q.begin(), q.end());
    std::array<Action, kActionCount> ties{};
    int count = 0;
    for (Action a : kAllActions)
        if (q[coopdyna::index(a)] == best) ties[count++] = a;
    return ties[rng.below(static_cast<std::uint32_t>(count))];
}

int DynaAgent::decisionsHere(Cell c) const {
    const int i = index(c);
    return decisionLeg_[i] == legSerial_ ? decisionCount_[i] : 0;
}

std::vector<std::pair<int, int>> DynaAgent::decisionCounts() const {
    std::vector<std::pair<int, int>> out;
    for (int i = 0; i < shape_.cellCount(); ++i)
        if (decisionLeg_[i] == legSerial_ && decisionCount_[i] > 0)
            out.emplace_back(i, decisionCount_[i]);
    return out;
}

void DynaAgent::setDecisionCounts(const std::vector<std::pair<int, int>>& counts) {
    ++legSerial_; // forgets every count of the leg before
    for (const auto& [cell, count] : counts) {
        if (cell < 0 || cell >= shape_.cellCount()) continue;
        decisionLeg_[cell] = legSerial_;
        decisionCount_[cell] = static_cast<std::uint16_t>(std::clamp(count, 0, 65535));
    }
}

float DynaAgent::decisionTemperature() const {
    if (params_.revisitScale <= 0) return 1.0f;
    return std::max(1.0f, static_cast<float>(decisionsHere(position_) / params_.revisitScale));
}

std::optional<Cell> DynaAgent::target() const {
    if (leg_ == Leg::Back) return model_.home();
    return model_.goal();
}

int DynaAgent::targetIndex() const {
    const auto t = target();
    return t ? index(*t) : -1;
}

// One TD update for the transition (x, a) -> y: delta = r + gamma V(y) - V(x); V(x) += beta delta;
// w[x][a] += alpha delta. Entering the target gives r = 1 and its value counts as 0; every other
// step costs the step cost. Dyna-Q instead: Q(x,a) += alpha (r + gamma max_b Q(y,b) - Q(x,a)).
float DynaAgent::update(int x, Action a, int y, int target) {
    const bool reached = y == target;
    const float reward = reached ? 1.0f : -static_cast<float>(params_.stepCost);
    const float gamma = static_cast<float>(params_.gamma);
    const float alpha = static_cast<float>(params_.alpha);
    const float limit = static_cast<float>(params_.policyLimit);
    if (params_.planner == PlannerKind::DynaQ) {
        const auto& qy = policy_.row(y);
        const float next = reached ? 0.0f : *std::max_element(qy.begin(), qy.end());
        const float delta = reward + gamma * next - policy_.value(x, a);
        policy_.set(x, a, std::clamp(policy_.value(x, a) + alpha * delta, -limit, limit));
        return delta;
    }
    std::vector<float>& v = values_[static_cast<int>(leg_)];
    const float next = reached ? 0.0f : v[y];
    const float delta = reward + gamma * next - v[x];
    v[x] += static_cast<float>(params_.beta) * delta;
    policy_.set(x, a, std::clamp(policy_.value(x, a) + alpha * delta, -limit, limit));
    return delta;
}

// The map's prediction for (x, a): blocked by a known obstacle or the edge means staying.
int DynaAgent::predict(int x, Action a) const {
    const int y = (*neighbours_)[x][coopdyna::index(a)];
    return (y < 0 || model_.knownObstacle(y)) ? x : y;
}

// The TD error an update of (x, a) would have now (Dyna-PI's delta).
float DynaAgent::tdError(int x, Action a, int target) const {
    const std::vector<float>& v = values_[static_cast<int>(leg_)];
    const int y = predict(x, a);
    const bool reached = y == target;
    const float reward = reached ? 1.0f : -static_cast<float>(params_.stepCost);
    return reward + static_cast<float>(params_.gamma) * (reached ? 0.0f : v[y]) - v[x];
}

void DynaAgent::plan(Random& rng, int steps) {
    if (steps > 0) plannedSteps_ += steps;
    switch (params_.planner) {
    case PlannerKind::DynaPi:
        planUniform(rng, steps);
        break;
    case PlannerKind::DynaQ:
        planQ(rng, steps);
        break;
    case PlannerKind::Prioritized:
        planPrioritized(rng, steps);
        break;
    }
}

long DynaAgent::planUntil(Random& rng, const std::atomic<bool>& stop, long minSteps,
                          long maxSteps) {
    maxSteps = std::max(0L, maxSteps);
    long done = std::clamp(minSteps, 0L, maxSteps);
    if (done > 0) plan(rng, static_cast<int>(std::min<long>(done, 1000000000L)));
    while (done < maxSteps && !stop.load(std::memory_order_acquire)) {
        if (params_.planner == PlannerKind::Prioritized && sweep_.empty()) break;
        const long n = std::min(kStopCheckSteps, maxSteps - done);
        plan(rng, static_cast<int>(n));
        done += n;
    }
    return done;
}

const std::vector<int>& DynaAgent::planningStates(int target) {
    if (!params_.freeSpace || target < 0) return model_.knownFree();
    // An unknown cell is planned like a free one: a hypothetical step into it is not blocked (as
    // always), and now its own value is learned too, so a route through cells nobody has seen is
    // worth what it would be worth if they were open. Rebuilt when the map changes (at most once
    // per real step), in cell order.
    if (openCellsRevision_ != model_.revision()) {
        openCells_.clear();
        for (int i = 0; i < shape_.cellCount(); ++i)
            if (!model_.knownObstacle(i)) openCells_.push_back(i);
        openCellsRevision_ = model_.revision();
    }
    return openCells_;
}

void DynaAgent::planUniform(Random& rng, int steps) {
    const auto& next = *neighbours_;
    const int target = targetIndex();
    const std::vector<int>& known = planningStates(target);
    const auto n = static_cast<std::uint32_t>(known.size());
    // One 64-bit draw b picks the state, i = floor(b n / 2^64). Given i, the fraction of b n / 2^64
    // is uniform on a grid of spacing n 2^-64 (b n mod 2^64 steps by n over the b that give i), so
    // with n <= 2^16 it serves as eq. (1)'s uniform number on a fast row: an error of at most
    // 2^-47 per boundary, 5e-7 relative to the rarest action of a fast row (PolicyTable). Larger
    // maps, and rows that are not fast, draw their own number (docs/learning-rules.md, "eq. (1)").
    __extension__ using Wide = unsigned __int128;
    const bool shareDraw = n <= (1u << 16);
    for (int k = 0; k < steps; ++k) {
        const std::uint64_t bits = rng.bits();
        const Wide scaled = static_cast<Wide>(bits) * n;
        const int x = known[static_cast<std::size_t>(scaled >> 64)];
        if (x == target) continue; // the target is terminal: nothing to learn from it
        Action a;
        if (shareDraw && policy_.fastRow(x))
            a = policy_.chooseFast(
                x, static_cast<double>(static_cast<std::uint64_t>(scaled) >> 11) * 0x1.0p-53);
        else
            a = policy_.choose(x, rng);
        int y = next[x][coopdyna::index(a)];
        if (y < 0 || model_.knownObstacle(y)) y = x; // the model predicts: blocked, stay
        update(x, a, y, target);
    }
}

// Dyna-Q's planning (Sutton & Barto, Example 8.1): a known state and any action, the map's
// prediction, one Q-learning update.
void DynaAgent::planQ(Random& rng, int steps) {
    const std::vector<int>& known = model_.knownFree();
    const auto n = static_cast<std::uint32_t>(known.size());
    const int target = targetIndex();
    for (int k = 0; k < steps; ++k) {
        const std::uint64_t bits = rng.bits();
        const int x = known[((bits >> 32) * n) >> 32];
        if (x == target) continue;
        const Action a = kAllActions[bits & 3u];
        update(x, a, predict(x, a), target);
    }
}

RealStepReport DynaAgent::realStep(Action action, StepOutcome outcome, bool enteredGoal, bool learn,
                                   Random& rng, int planningSteps) {
    RealStepReport report;
    report.leg = leg_;
    const int x = index(position_);
    if (decisionLeg_[x] != legSerial_) {
        decisionLeg_[x] = legSerial_;
        decisionCount_[x] = 0;
    }
    if (decisionCount_[x] < 65535) ++decisionCount_[x];
    const Cell ahead = neighbour(position_, action);
    int y = x;
    if (outcome == StepOutcome::BlockedByObstacle) {
        if (model_.markBlocked(ahead)) {
            report.discoveredObstacle = ahead;
            // Its other known neighbours valued it as open (a frontier): their backups are stale.
            if (params_.sweepPolicy == SweepPolicy::Values) seedSweepAround(ahead);
        }
    } else if (outcome == StepOutcome::Moved) {
        model_.markFree(ahead);
        if (enteredGoal && model_.markGoal(ahead)) {
            report.discoveredGoal = ahead;
            sweepGoalKnown();
        }
        position_ = ahead;
        y = index(ahead);
    }
    const int target = targetIndex();
    if (learn && outcome != StepOutcome::Stayed) {
        const float delta = update(x, action, y, target);
        if (params_.planner == PlannerKind::Prioritized) sweepAfterRealStep(x, delta, target);
        report.shared = SharedPolicyValue{{shape_.cellAt(x), action}, policy_.value(x, action)};
        // Only goal-directed values mean the same to every robot: a back-leg value travels as the
        // entry the transformation pairs it with (docs/learning-rules.md, "orientation").
        if (leg_ == Leg::Back && params_.sharing == SharingRule::Oriented)
            if (auto partner = transformPartner(model_, report.shared->entry, deadEnds()))
                report.shared->entry = *partner;
    }
    report.legEnded = y == target && target >= 0 && outcome == StepOutcome::Moved;
    plan(rng, planningSteps);
    if (report.legEnded) {
        ++legSerial_;
        if (symmetric_) {
            turnRound();
        } else {
            position_ = model_.home(); // classic Dyna: put back home (simulation only)
        }
    }
    return report;
}

// Section 2.2: transform the policy, move the reward to the other end, switch evaluations.
void DynaAgent::turnRound() {
    transformPolicy(policy_, model_, deadEnds());
    leg_ = leg_ == Leg::Forward ? Leg::Back : Leg::Forward;
    if (leg_ == Leg::Forward) {
        const float limit = static_cast<float>(params_.policyLimit);
        for (const auto& [slot, p] : pending_) {
            const Action a = static_cast<Action>(slot % kActionCount);
            const int x = slot / kActionCount;
            const double w =
                std::ldexp(static_cast<double>(policy_.value(x, a)), -std::min(p.count, 1000));
            policy_.set(x, a, std::clamp(static_cast<float>(w + p.offset), -limit, limit));
        }
        pending_.clear();
    }
    // The old priorities belonged to the other evaluation; the transformed policy and the new
    // reward make every backup of this leg's evaluation stale.
    if (params_.planner == PlannerKind::Prioritized) seedSweepEverywhere();
}

const std::vector<char>& DynaAgent::deadEnds() {
    if (!params_.keepDeadEnds) {
        deadEnds_.clear(); // the paper's scheme everywhere
        return deadEnds_;
    }
    // The dead ends depend on the known obstacles, the home and the goal only (unknown cells count
    // as open): a newly known free cell does not change them.
    if (deadEndsRevision_ != model_.obstacleRevision()) {
        if (model_.goal())
            deadEnds_ = knownDeadEnds(model_, model_.home(), *model_.goal());
        else
            deadEnds_.clear(); // without the goal nothing is known to be off the way
        deadEndsRevision_ = model_.obstacleRevision();
    }
    return deadEnds_;
}

std::size_t DynaAgent::pendingPolicyValues() const {
    std::size_t n = 0;
    for (const auto& [slot, p] : pending_)
        n += static_cast<std::size_t>(p.count);
    return n;
}

void DynaAgent::average(const SharedPolicyValue& shared) {
    const float limit = static_cast<float>(params_.policyLimit);
    const float w = policy_.value(shared.entry.cell, shared.entry.action);
    policy_.set(shared.entry.cell, shared.entry.action,
                std::clamp((w + shared.value) / 2.0f, -limit, limit));
}

void DynaAgent::receivePolicyValue(const SharedPolicyValue& shared) {
    if (!shape_.contains(shared.entry.cell)) return;
    // The sender stood there: the cell is free, and a hypothetical step may start from it. What
    // this robot has sensed itself (a robot parked there on the rig) outweighs the message.
    if (params_.markFreeOnReceipt && model_.knowledge(shared.entry.cell) == CellKnowledge::Unknown)
        model_.markFree(shared.entry.cell);
    if (!symmetric_ || leg_ == Leg::Forward || params_.sharing == SharingRule::Paper) {
        average(shared);
        if (params_.planner == PlannerKind::Prioritized)
            seedSweepAt(shape_.indexOf(shared.entry.cell), shared.entry.action);
    } else {
        PendingAverage& p = pending_[shape_.indexOf(shared.entry.cell) * kActionCount +
                                     coopdyna::index(shared.entry.action)];
        p.offset = p.offset / 2 + shared.value / 2.0;
        ++p.count;
    }
}

} // namespace coopdyna
