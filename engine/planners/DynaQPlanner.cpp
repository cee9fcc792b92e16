#include "planners/DynaQPlanner.h"

#include "plugins/StateText.h"

#include <cmath>

namespace coopdyna {

const PluginParameter& dynaQEpsilonParameter() {
    static const PluginParameter p = [] {
        PluginParameter p =
            realParameter("epsilon", 0, 1, "0.1", "0.1", "dyna-q: exploration rate (default 0.1).");
        p.described = PluginParameter::Described::Never;
        return p;
    }();
    return p;
}

const PluginParameter& qModelParameter() {
    static const PluginParameter p = [] {
        PluginParameter p = choiceParameter(
            "q-model", {"map", "tried"}, "map", "map",
            "dyna-q: map (plan any known state and action through the robot's map; project) or "
            "tried (Sutton & Barto's model: only the state-actions tried for real).");
        p.described = PluginParameter::Described::WhenChanged;
        return p;
    }();
    return p;
}

float qUpdate(DynaAgent& agent, int x, Action a, int y, int target, float bonus) {
    const DynaParameters& params = agent.parameters();
    PolicyTable& q = agent.mutablePolicy();
    const bool reached = y == target;
    float reward = reached ? 1.0f : -static_cast<float>(params.stepCost);
    if (bonus != 0.0f) reward += bonus; // Dyna-Q+ (without one the numbers are Dyna-Q's as before)
    const float gamma = static_cast<float>(params.gamma);
    const float alpha = static_cast<float>(params.alpha);
    const float limit = static_cast<float>(params.policyLimit);
    const auto& qy = q.row(y);
    const float next = reached ? 0.0f : *std::max_element(qy.begin(), qy.end());
    const float delta = reward + gamma * next - q.value(x, a);
    q.set(x, a, std::clamp(q.value(x, a) + alpha * delta, -limit, limit));
    return delta;
}

Action epsilonGreedy(const DynaAgent& agent, Random& rng, double epsilon) {
    const int x = agent.shape().indexOf(agent.position());
    if (rng.uniform() < epsilon) return kAllActions[rng.below(kActionCount)];
    const auto& q = agent.policy().row(x);
    const float best = *std::max_element(q.begin(), q.end());
    std::array<Action, kActionCount> ties{};
    int count = 0;
    for (Action a : kAllActions)
        if (q[coopdyna::index(a)] == best) ties[count++] = a;
    return ties[rng.below(static_cast<std::uint32_t>(count))];
}

void TriedModel::reset(int cells) {
    next_.assign(static_cast<std::size_t>(cells) * kActionCount, -1);
    last_.assign(static_cast<std::size_t>(cells) * kActionCount, -1);
    observed_.clear();
    clock_ = 0;
}

void TriedModel::record(int x, Action a, int y) {
    const int slot = x * kActionCount + coopdyna::index(a);
    bool seen = false;
    for (int b = 0; b < kActionCount; ++b)
        seen = seen || next_[x * kActionCount + b] >= 0;
    if (!seen) observed_.push_back(x);
    next_[slot] = y;
    last_[slot] = clock_;
    ++clock_;
}

void TriedModel::write(std::string& out) const {
    std::string entries;
    long count = 0;
    for (int x : observed_)
        for (int b = 0; b < kActionCount; ++b) {
            const int slot = x * kActionCount + b;
            if (next_[slot] < 0) continue;
            entries += " " + std::to_string(slot) + " " + std::to_string(next_[slot]) + " " +
                       std::to_string(last_[slot]);
            ++count;
        }
    out += " " + std::to_string(count) + " " + std::to_string(clock_) + entries;
}

void TriedModel::read(StateReader& in, int cells) {
    const long slots = static_cast<long>(cells) * kActionCount;
    const long count = in.integer("count", 0, slots);
    TriedModel m;
    m.reset(cells);
    m.clock_ = in.integer("clock", 0, 1L << 60);
    for (long k = 0; k < count; ++k) {
        const int slot = static_cast<int>(in.integer("entry", 0, slots - 1));
        const int y = static_cast<int>(in.integer("next cell", 0, cells - 1));
        const long last = in.integer("last tried", 0, m.clock_ - 1);
        if (m.next_[slot] >= 0) in.fail("entry " + std::to_string(slot) + " twice");
        const int x = slot / kActionCount;
        bool seen = false;
        for (int b = 0; b < kActionCount; ++b)
            seen = seen || m.next_[x * kActionCount + b] >= 0;
        if (!seen) m.observed_.push_back(x);
        m.next_[slot] = y;
        m.last_[slot] = last;
    }
    *this = std::move(m);
}

std::string_view DynaQPlanner::name() const {
    return kDynaQPlannerName;
}

void DynaQPlanner::start(DynaAgent& agent) {
    if (model_ == QModel::Tried) tried_.reset(agent.shape().cellCount());
}

void DynaQPlanner::writeState(std::string& out) const {
    if (model_ == QModel::Tried)
        tried_.write(out);
    else
        Planner::writeState(out);
}

void DynaQPlanner::readState(StateReader& in, const DynaAgent& agent) {
    if (model_ == QModel::Tried)
        tried_.read(in, agent.shape().cellCount());
    else
        Planner::readState(in, agent);
}

std::unique_ptr<Planner> DynaQPlanner::clone() const {
    return std::make_unique<DynaQPlanner>(*this);
}

void DynaQPlanner::assign(const Planner& other) {
    *this = static_cast<const DynaQPlanner&>(other);
}

Action DynaQPlanner::choose(const DynaAgent& agent, Random& rng) const {
    return epsilonGreedy(agent, rng, epsilon_);
}

float DynaQPlanner::learn(DynaAgent& agent, int x, Action a, int y, int target) {
    if (model_ == QModel::Tried) tried_.record(x, a, y);
    return qUpdate(agent, x, a, y, target);
}

// Dyna-Q's planning (Sutton & Barto, Example 8.1): a known state and any action, the map's
// prediction, one Q-learning update.
void DynaQPlanner::plan(DynaAgent& agent, Random& rng, int steps) {
    if (model_ == QModel::Tried) {
        // The book's: a state acted in before, an action taken there, the outcome seen then.
        const std::vector<int>& observed = tried_.observed();
        const auto n = static_cast<std::uint32_t>(observed.size());
        if (n == 0) return;
        const int target = agent.targetIndex();
        for (int k = 0; k < steps; ++k) {
            const std::uint64_t bits = rng.bits();
            const int x = observed[((bits >> 32) * n) >> 32];
            std::array<Action, kActionCount> taken{};
            std::uint32_t count = 0;
            for (Action a : kAllActions)
                if (tried_.next(x, a) >= 0) taken[count++] = a;
            const Action a = taken[((bits & 0xffffffffu) * count) >> 32];
            qUpdate(agent, x, a, tried_.next(x, a), target);
        }
        return;
    }
    const std::vector<int>& known = agent.model().knownFree();
    const auto n = static_cast<std::uint32_t>(known.size());
    const int target = agent.targetIndex();
    for (int k = 0; k < steps; ++k) {
        const std::uint64_t bits = rng.bits();
        const int x = known[((bits >> 32) * n) >> 32];
        if (x == target) continue;
        const Action a = kAllActions[bits & 3u];
        qUpdate(agent, x, a, agent.predict(x, a), target);
    }
}

PlannerInfo dynaQPlannerInfo() {
    PlannerInfo info;
    info.name = kDynaQPlannerName;
    info.title = "Dyna-Q";
    info.help = "Sutton & Barto 8.1: Q-learning, epsilon-greedy, uniform planning";
    info.parameters = {dynaQEpsilonParameter(), qModelParameter()};
    // The textbook's settings: alpha 0.1, gamma 0.95, reward only at the goal.
    info.learningDefaults = {{"alpha", 0.1}, {"gamma", 0.95}, {"step-cost", 0.0}};
    info.make = [](const DynaParameters& params) -> std::unique_ptr<Planner> {
        return std::make_unique<DynaQPlanner>(
            optionNumber(params.plannerOptions, dynaQEpsilonParameter()),
            optionText(params.plannerOptions, qModelParameter()) == "tried" ? QModel::Tried
                                                                            : QModel::Map);
    };
    // Q-learning's step Q = (1 - alpha) Q + alpha (r + gamma max Q') is a convex combination only
    // for alpha <= 1; above it each update overshoots (alpha 4: the error times -3) and without a
    // bound the values reach infinity, then NaN, within a few hundred steps (docs/planners.md).
    info.check = [](const DynaParameters& params) -> std::optional<std::string> {
        if (params.alpha > 1 && !std::isfinite(params.policyLimit))
            return "dyna-q with alpha above 1 needs a policy limit: without one its Q values grow "
                   "to infinity (give --policy-limit W or --alpha at most 1)";
        return std::nullopt;
    };
    return info;
}

} // namespace coopdyna
