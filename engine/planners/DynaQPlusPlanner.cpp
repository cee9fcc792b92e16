#include "planners/DynaQPlusPlanner.h"

#include <cmath>

namespace coopdyna {

namespace {

const PluginParameter& kappaParameter() {
    static const PluginParameter p = [] {
        PluginParameter p = realParameter("kappa", 0, 1, "0.001", "0.001",
                                          "dyna-q-plus: the exploration bonus kappa * sqrt(tau) of "
                                          "its planning (default 0.001).");
        return p;
    }();
    return p;
}

} // namespace

std::string_view DynaQPlusPlanner::name() const {
    return kDynaQPlusPlannerName;
}

std::unique_ptr<Planner> DynaQPlusPlanner::clone() const {
    return std::make_unique<DynaQPlusPlanner>(*this);
}

void DynaQPlusPlanner::assign(const Planner& other) {
    *this = static_cast<const DynaQPlusPlanner&>(other);
}

void DynaQPlusPlanner::start(DynaAgent& agent) {
    tried_.reset(agent.shape().cellCount());
}

Action DynaQPlusPlanner::choose(const DynaAgent& agent, Random& rng) const {
    return epsilonGreedy(agent, rng, epsilon_);
}

float DynaQPlusPlanner::learn(DynaAgent& agent, int x, Action a, int y, int target) {
    tried_.record(x, a, y);
    return qUpdate(agent, x, a, y, target);
}

void DynaQPlusPlanner::plan(DynaAgent& agent, Random& rng, int steps) {
    const std::vector<int>& states =
        model_ == QModel::Tried ? tried_.observed() : agent.model().knownFree();
    const auto n = static_cast<std::uint32_t>(states.size());
    if (n == 0) return;
    const int target = agent.targetIndex();
    const float kappa = static_cast<float>(kappa_);
    for (int k = 0; k < steps; ++k) {
        const std::uint64_t bits = rng.bits();
        const int x = states[((bits >> 32) * n) >> 32];
        if (x == target) continue;
        const Action a = kAllActions[bits & 3u];
        // Never tried: back to the same state with reward 0 (the book's footnote); tried: where
        // the model says (the map's prediction, or where it led last time).
        const int seen = tried_.next(x, a);
        const int y = seen < 0 ? x : model_ == QModel::Tried ? seen : agent.predict(x, a);
        const float bonus = kappa * std::sqrt(static_cast<float>(tried_.since(x, a)));
        if (seen < 0) {
            // r = 0 + bonus, however the learning parameters price a step.
            const DynaParameters& params = agent.parameters();
            PolicyTable& q = agent.mutablePolicy();
            const auto& row = q.row(x);
            const float best = *std::max_element(row.begin(), row.end());
            const float limit = static_cast<float>(params.policyLimit);
            const float delta = bonus + static_cast<float>(params.gamma) * best - q.value(x, a);
            q.set(x, a,
                  std::clamp(q.value(x, a) + static_cast<float>(params.alpha) * delta, -limit,
                             limit));
        } else {
            qUpdate(agent, x, a, y, target, bonus);
        }
    }
}

void DynaQPlusPlanner::writeState(std::string& out) const {
    tried_.write(out);
}

void DynaQPlusPlanner::readState(StateReader& in, const DynaAgent& agent) {
    tried_.read(in, agent.shape().cellCount());
}

PlannerInfo dynaQPlusPlannerInfo() {
    PlannerInfo info;
    info.name = kDynaQPlusPlannerName;
    info.title = "Dyna-Q+";
    info.help = "Sutton & Barto 8.3: Dyna-Q with a bonus kappa sqrt(tau) for long-untried actions";
    info.parameters = {dynaQEpsilonParameter(), qModelParameter(), kappaParameter()};
    info.learningDefaults = {{"alpha", 0.1}, {"gamma", 0.95}, {"step-cost", 0.0}};
    info.make = [](const DynaParameters& params) -> std::unique_ptr<Planner> {
        const PluginOptions& o = params.plannerOptions;
        return std::make_unique<DynaQPlusPlanner>(
            optionNumber(o, dynaQEpsilonParameter()), optionNumber(o, kappaParameter()),
            optionText(o, qModelParameter()) == "tried" ? QModel::Tried : QModel::Map);
    };
    info.check = [](const DynaParameters& params) -> std::optional<std::string> {
        if (params.alpha > 1 && !std::isfinite(params.policyLimit))
            return "dyna-q-plus with alpha above 1 needs a policy limit: without one its Q values "
                   "grow to infinity (give --policy-limit W or --alpha at most 1)";
        return std::nullopt;
    };
    return info;
}

} // namespace coopdyna
