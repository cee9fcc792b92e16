#include "learning/DynaAgent.h"

#include <algorithm>

namespace coopdyna {

namespace {

// Dense neighbour indices (-1 outside the grid), shared by every agent on grids of one shape.
std::shared_ptr<const std::vector<std::array<int, kActionCount>>> neighbourTable(GridShape shape) {
    auto table = std::make_shared<std::vector<std::array<int, kActionCount>>>(shape.cellCount());
    for (int i = 0; i < shape.cellCount(); ++i)
        for (Action a : kAllActions) {
            const Cell n = neighbour(shape.cellAt(i), a);
            (*table)[i][coopdyna::index(a)] = shape.contains(n) ? shape.indexOf(n) : -1;
        }
    return table;
}

} // namespace

DynaAgent::DynaAgent(GridShape shape, Cell home, DynaParameters params, bool symmetric)
    : shape_(shape), params_(params), symmetric_(symmetric), neighbours_(neighbourTable(shape)),
      model_(shape, home), policy_(shape),
      values_{std::vector<float>(shape.cellCount(), 0.0f), std::vector<float>(shape.cellCount(), 0.0f)},
      position_(home), decisionLeg_(shape.cellCount(), 0), decisionCount_(shape.cellCount(), 0) {}

int DynaAgent::decisionsHere(Cell c) const {
    const int i = index(c);
    return decisionLeg_[i] == legSerial_ ? decisionCount_[i] : 0;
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
// w[x][a] += alpha delta. Entering the target gives r = 1 and its value counts as 0; every other step
// costs the step cost.
void DynaAgent::update(int x, Action a, int y, int target) {
    std::vector<float>& v = values_[static_cast<int>(leg_)];
    const bool reached = y == target;
    const float reward = reached ? 1.0f : -static_cast<float>(params_.stepCost);
    const float next = reached ? 0.0f : v[y];
    const float delta = reward + static_cast<float>(params_.gamma) * next - v[x];
    v[x] += static_cast<float>(params_.beta) * delta;
    const float limit = static_cast<float>(params_.policyLimit);
    policy_.set(x, a, std::clamp(policy_.value(x, a) + static_cast<float>(params_.alpha) * delta,
                                 -limit, limit));
}

void DynaAgent::plan(Random& rng, int steps) {
    const std::vector<int>& known = model_.knownFree();
    const auto n = static_cast<std::uint32_t>(known.size());
    const auto& next = *neighbours_;
    const int target = targetIndex();
    for (int k = 0; k < steps; ++k) {
        // One 64-bit draw: the high half picks the state, the low half the action (eq. (1)).
        const std::uint64_t bits = rng.bits();
        const int x = known[((bits >> 32) * n) >> 32];
        if (x == target) continue; // the target is terminal: nothing to learn from it
        const Action a = policy_.choose(x, static_cast<float>(bits & 0xFFFFFFFFu) * 0x1.0p-32f);
        int y = next[x][coopdyna::index(a)];
        if (y < 0 || model_.knownObstacle(y)) y = x; // the model predicts: blocked, stay
        update(x, a, y, target);
    }
}

RealStepReport DynaAgent::realStep(Action action, StepOutcome outcome, bool enteredGoal, bool learn,
                                   Random& rng) {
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
        if (model_.markObstacle(ahead)) report.discoveredObstacle = ahead;
    } else if (outcome == StepOutcome::Moved) {
        model_.markFree(ahead);
        if (enteredGoal && model_.markGoal(ahead)) report.discoveredGoal = ahead;
        position_ = ahead;
        y = index(ahead);
    }
    const int target = targetIndex();
    if (learn && outcome != StepOutcome::Stayed) {
        update(x, action, y, target);
        report.shared = SharedPolicyValue{{shape_.cellAt(x), action}, policy_.value(x, action)};
        // Only goal-directed values mean the same to every robot: a back-leg value travels as the
        // entry the transformation pairs it with (docs/learning-rules.md, "orientation").
        if (leg_ == Leg::Back)
            if (auto partner = transformPartner(model_, report.shared->entry))
                report.shared->entry = *partner;
    }
    report.legEnded = y == target && target >= 0 && outcome == StepOutcome::Moved;
    plan(rng, params_.planningSteps);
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
    transformPolicy(policy_, model_);
    leg_ = leg_ == Leg::Forward ? Leg::Back : Leg::Forward;
    if (leg_ == Leg::Forward) {
        for (const SharedPolicyValue& v : pending_) average(v);
        pending_.clear();
    }
}

void DynaAgent::average(const SharedPolicyValue& shared) {
    const float limit = static_cast<float>(params_.policyLimit);
    const float w = policy_.value(shared.entry.cell, shared.entry.action);
    policy_.set(shared.entry.cell, shared.entry.action,
                std::clamp((w + shared.value) / 2.0f, -limit, limit));
}

void DynaAgent::receivePolicyValue(const SharedPolicyValue& shared) {
    if (!shape_.contains(shared.entry.cell)) return;
    // The sender stood there: the cell is free, and a hypothetical step may start from it.
    model_.markFree(shared.entry.cell);
    if (!symmetric_ || leg_ == Leg::Forward)
        average(shared);
    else
        pending_.push_back(shared);
}

} // namespace coopdyna
