#include "planners/DynaPiPlanner.h"

#include <cmath>

namespace coopdyna {

namespace {

const PluginParameter& bonusParameter() {
    static const PluginParameter p = [] {
        PluginParameter p = realParameter(
            "pi-bonus", 0, 1, "0", "0",
            "dyna-pi: Dyna-Q+'s exploration bonus kappa * sqrt(tau) in its planning (default 0: "
            "off, the paper).");
        p.described = PluginParameter::Described::WhenChanged;
        return p;
    }();
    return p;
}

} // namespace

std::string_view DynaPiPlanner::name() const {
    return kDynaPiPlannerName;
}

std::unique_ptr<Planner> DynaPiPlanner::clone() const {
    return std::make_unique<DynaPiPlanner>(*this);
}

void DynaPiPlanner::assign(const Planner& other) {
    *this = static_cast<const DynaPiPlanner&>(other); // state only with a bonus
}

void DynaPiPlanner::start(DynaAgent& agent) {
    if (bonus_ > 0) tried_.reset(agent.shape().cellCount());
}

float DynaPiPlanner::learn(DynaAgent& agent, int x, Action a, int y, int target) {
    if (bonus_ > 0) tried_.record(x, a, y);
    return agent.tdUpdate(x, a, y, target);
}

void DynaPiPlanner::writeState(std::string& out) const {
    if (bonus_ > 0)
        tried_.write(out);
    else
        Planner::writeState(out);
}

void DynaPiPlanner::readState(StateReader& in, const DynaAgent& agent) {
    if (bonus_ > 0)
        tried_.read(in, agent.shape().cellCount());
    else
        Planner::readState(in, agent);
}

void DynaPiPlanner::planWithBonus(DynaAgent& agent, Random& rng, int steps) {
    const int target = agent.targetIndex();
    const std::vector<int>& known = agent.planningStates(target);
    const DynaParameters& params = agent.parameters();
    PolicyTable& policy = agent.mutablePolicy();
    std::vector<float>& v = agent.currentEvaluation();
    const auto n = static_cast<std::uint32_t>(known.size());
    const float kappa = static_cast<float>(bonus_);
    const float gamma = static_cast<float>(params.gamma);
    const float cost = -static_cast<float>(params.stepCost);
    const float alpha = static_cast<float>(params.alpha);
    const float beta = static_cast<float>(params.beta);
    const float limit = static_cast<float>(params.policyLimit);
    for (int k = 0; k < steps; ++k) {
        const std::uint64_t bits = rng.bits();
        const int x = known[((bits >> 32) * n) >> 32];
        if (x == target) continue;
        std::array<float, kActionCount> delta{};
        const auto pi = policy.probabilities(x);
        double expected = 0;
        for (Action b : kAllActions) {
            const int y = agent.predict(x, b);
            const float r = (y == target ? 1.0f : cost) +
                            kappa * std::sqrt(static_cast<float>(tried_.since(x, b)));
            const float d = r + gamma * (y == target ? 0.0f : v[y]) - v[x];
            delta[coopdyna::index(b)] = d;
            expected += pi[coopdyna::index(b)] * d;
        }
        const Action a = kAllActions[bits & 3u];
        policy.set(
            x, a,
            std::clamp(policy.value(x, a) + alpha * delta[coopdyna::index(a)], -limit, limit));
        v[x] += beta * static_cast<float>(expected);
    }
}

void DynaPiPlanner::plan(DynaAgent& agent, Random& rng, int steps) {
    if (bonus_ > 0) {
        planWithBonus(agent, rng, steps);
        return;
    }
    const auto& next = agent.neighbours();
    const int target = agent.targetIndex();
    const std::vector<int>& known = agent.planningStates(target);
    const WorldModel& model = agent.model();
    PolicyTable& policy = agent.mutablePolicy();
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
        if (shareDraw && policy.fastRow(x))
            a = policy.chooseFast(x, static_cast<double>(static_cast<std::uint64_t>(scaled) >> 11) *
                                         0x1.0p-53);
        else
            a = policy.choose(x, rng);
        int y = next[x][coopdyna::index(a)];
        if (y < 0 || model.knownObstacle(y)) y = x; // the model predicts: blocked, stay
        agent.tdUpdate(x, a, y, target);
    }
}

PlannerInfo dynaPiPlannerInfo() {
    PlannerInfo info;
    info.name = kDynaPiPlannerName;
    info.title = "Dyna-PI (paper)";
    info.help = "the paper: policy w and evaluation V (TD), Boltzmann choice, uniform planning";
    info.parameters = {bonusParameter()};
    info.make = [](const DynaParameters& params) -> std::unique_ptr<Planner> {
        return std::make_unique<DynaPiPlanner>(
            optionNumber(params.plannerOptions, bonusParameter()));
    };
    info.plansFreeSpace = true;
    info.paperPreset = true;
    return info;
}

} // namespace coopdyna
