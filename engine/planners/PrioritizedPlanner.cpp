#include "planners/PrioritizedPlanner.h"

#include "plugins/StateText.h"

#include <algorithm>
#include <cmath>

namespace coopdyna {

namespace {

constexpr const char* kPrioritizedName = "prioritized";

const PluginParameter& policyParameter() {
    static const PluginParameter p = [] {
        PluginParameter p = choiceParameter(
            "sweep-policy", {"values", "td"}, "values", "td",
            "prioritized: values (a backup sets the policy row from the action values, a bumped "
            "obstacle seeds its neighbours; project) or td (Dyna-PI's accumulated policy step; "
            "paper).");
        p.column = "sweep_policy";
        return p;
    }();
    return p;
}

const PluginParameter& focusParameter() {
    static const PluginParameter p = [] {
        PluginParameter p = choiceParameter(
            "sweep-focus", {"none", "robot"}, "none", "none",
            "prioritized: none (the highest priority anywhere; both presets) or robot (while the "
            "goal is unknown, a priority is divided by 1 + d / 4, d the distance to the robot).");
        p.described = PluginParameter::Described::WhenChanged;
        return p;
    }();
    return p;
}

const PluginParameter& thresholdParameter() {
    static const PluginParameter p = [] {
        PluginParameter p =
            realParameter("priority-threshold", 0, 1, "0.0001", "0.0001",
                          "prioritized: the smallest |TD error| worth queueing (default 0.0001).");
        p.described = PluginParameter::Described::Never;
        return p;
    }();
    return p;
}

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

std::string_view PrioritizedPlanner::name() const {
    return kPrioritizedName;
}

std::unique_ptr<Planner> PrioritizedPlanner::clone() const {
    return std::make_unique<PrioritizedPlanner>(*this);
}

void PrioritizedPlanner::assign(const Planner& other) {
    *this = static_cast<const PrioritizedPlanner&>(other); // SweepQueue reuses its buffers
}

// --sweep-focus robot: while the target is unknown, a state d cells (Manhattan) from the robot is
// queued with its priority divided by 1 + d / 4. Exploring, every frontier the robot uses up lowers
// the values of the whole region that led to it, and the unfocused queue spends the budget on that
// wave wherever it is largest, while the robot's next decisions read only the states around it
// (docs/planners.md).
float PrioritizedPlanner::focus(const DynaAgent& agent, int x, int target) const {
    if (focus_ == Focus::None || target >= 0) return 1.0f;
    const Cell c = agent.shape().cellAt(x);
    const Cell at = agent.position();
    const int d = std::abs(c.row - at.row) + std::abs(c.col - at.col);
    return 1.0f / (1.0f + 0.25f * static_cast<float>(d));
}

std::vector<std::pair<int, float>> PrioritizedPlanner::queueEntries() const {
    std::vector<std::pair<int, float>> out;
    out.reserve(sweep_.queued().size());
    for (int x : sweep_.queued())
        out.emplace_back(x, sweep_.priority(x));
    std::sort(out.begin(), out.end());
    return out;
}

bool PrioritizedPlanner::setQueueEntries(const std::vector<std::pair<int, float>>& entries) {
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

// The queue, `N cell priority ...` in cell order: the pop order depends only on that set.
void PrioritizedPlanner::writeState(std::string& out) const {
    const auto entries = queueEntries();
    out += " " + std::to_string(entries.size());
    for (const auto& [cell, priority] : entries) {
        out += " " + std::to_string(cell);
        appendFloat(out, priority);
    }
}

void PrioritizedPlanner::readState(StateReader& in, const DynaAgent& agent) {
    const int cells = agent.shape().cellCount();
    const long count = in.integer("count", 0, cells);
    std::vector<std::pair<int, float>> entries;
    for (long k = 0; k < count; ++k) {
        const int cell = static_cast<int>(in.integer("cell", 0, cells - 1));
        const float priority = in.number("priority");
        if (!(priority >= 0)) in.fail("a queued priority must not be negative");
        entries.emplace_back(cell, priority);
    }
    if (!setQueueEntries(entries)) in.fail("a cell queued twice");
}

// The evaluations start at the step cost's plateau -c / (1 - gamma), the value of never reaching
// the target: every change the sweeps then make is a rise, which prioritized sweeping carries
// across the map in one ordered pass. From 0, every state would have to be lowered by about c
// per backup, 1 / (1 - gamma) backups each (docs/planners.md, "Why the planning was slow").
void PrioritizedPlanner::start(DynaAgent& agent) {
    sweep_ = SweepQueue(agent.shape().cellCount());
    const DynaParameters& params = agent.parameters();
    if (params.stepCost <= 0 || params.gamma >= 1) return;
    const float plateau = static_cast<float>(-params.stepCost / (1.0 - params.gamma));
    for (Leg leg : {Leg::Forward, Leg::Back}) {
        auto& v = agent.mutableEvaluation(leg);
        std::fill(v.begin(), v.end(), plateau);
    }
}

// A full backup of state x over the map's (deterministic) model: every action's TD error
// delta_a = r + gamma V(y_a) - V(x) moves its policy value (w += alpha delta_a, Dyna-PI's policy
// update for each action), then V(x) becomes the policy's expected backup sum_a p{a|x} (r + gamma
// V(y_a)) under eq. (1) — the value the sampled update V += beta delta converges to. Returns the
// change of V(x).
float PrioritizedPlanner::sweepState(DynaAgent& agent, int x, int target) {
    if (x == target) return 0.0f;
    const DynaParameters& params = agent.parameters();
    const WorldModel& model = agent.model();
    PolicyTable& policy = agent.mutablePolicy();
    std::vector<float>& v = agent.currentEvaluation();
    const float gamma = static_cast<float>(params.gamma);
    // The policy step of a backup measures the TD errors in step costs (alpha / c; alpha without a
    // step cost): between neighbouring states values differ by about c, so alpha * delta alone
    // would need hundreds of backups of a state before its policy shows the way
    // (docs/planners.md).
    const float alpha =
        static_cast<float>(params.stepCost > 0 ? params.alpha / params.stepCost : params.alpha);
    const float limit = static_cast<float>(params.policyLimit);
    const float cost = -static_cast<float>(params.stepCost);
    const float old = v[x];
    std::array<float, kActionCount> q{};
    for (Action a : kAllActions) {
        const int y = agent.predict(x, a);
        q[coopdyna::index(a)] = y == target ? 1.0f : cost + gamma * valueOf(model, v, y, target);
    }
    if (policy_ == Policy::Values) {
        // The row from the action values: the best action at the limit, each other one alpha / c
        // times how much worse it is, at least 0 (eq. (1) over the action values in step costs,
        // within a spread of the limit; 8 and no floor without a limit). Accumulating TD steps of
        // that size saturates every action whose q is above the stale V(x) at +limit, and the row
        // forgets which of them is best (docs/planners.md).
        const float best = *std::max_element(q.begin(), q.end());
        const float top = std::isfinite(limit) ? limit : 8.0f;
        for (Action a : kAllActions) {
            const float w = policy.value(x, a);
            const float next = std::max(top - limit, top + alpha * (q[coopdyna::index(a)] - best));
            if (next != w) policy.set(x, a, next);
        }
    } else {
        for (Action a : kAllActions) {
            const float w = policy.value(x, a);
            const float next = std::clamp(w + alpha * (q[coopdyna::index(a)] - old), -limit, limit);
            if (next != w) policy.set(x, a, next);
        }
    }
    if (policy.fastRow(x)) {
        const auto& e = policy.weights(x); // e^w of a fast row: no overflow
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
        const auto pi = policy.probabilities(x);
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
void PrioritizedPlanner::queuePredecessors(DynaAgent& agent, int x, float change, int target) {
    const float p = static_cast<float>(agent.parameters().gamma) * std::abs(change);
    if (!(p > threshold_)) return;
    const WorldModel& model = agent.model();
    const auto& next = agent.neighbours();
    bool blocked = false;
    for (Action b : kAllActions) {
        const int m = next[x][coopdyna::index(b)];
        if (m < 0 || model.knownObstacle(m)) {
            blocked = true; // x's own move that way stays in x: x depends on itself
            continue;
        }
        if (plannable(model, m, target)) sweep_.push(m, p * focus(agent, m, target));
    }
    if (blocked && x != target) sweep_.push(x, p * focus(agent, x, target));
}

// The real step's own update (paper's TD rule) has moved V(x); the robot's next decision is taken
// where it stands now, so that state is backed up at once.
void PrioritizedPlanner::learnedRealStep(DynaAgent& agent, int x, float delta, int target) {
    if (x != target) sweep_.push(x, std::abs(delta));
    queuePredecessors(agent, x, static_cast<float>(agent.parameters().beta) * delta, target);
}

// Its other known neighbours valued the new obstacle as open (a frontier): their backups are
// stale. Under the td policy rule only the robot's cell is queued (by the real step's update).
void PrioritizedPlanner::obstacleSensed(DynaAgent& agent, Cell c) {
    if (policy_ == Policy::Values) seedAround(agent, c);
}

void PrioritizedPlanner::seedAround(DynaAgent& agent, Cell c) {
    const GridShape shape = agent.shape();
    if (!shape.contains(c)) return;
    const int target = agent.targetIndex();
    const int x = shape.indexOf(c);
    const WorldModel& model = agent.model();
    const auto& next = agent.neighbours();
    for (Action b : kAllActions) {
        const int m = next[x][coopdyna::index(b)];
        if (m >= 0 && plannable(model, m, target))
            sweep_.push(m, focus(agent, m, target)); // a new goal or wall changes their backup
    }
}

// A known obstacle has gone (the world changed): the cell is a state to back up now, and its
// neighbours' backups predicted a wall there.
void PrioritizedPlanner::obstacleCleared(DynaAgent& agent, Cell c) {
    const int x = agent.shape().indexOf(c);
    const int target = agent.targetIndex();
    if (plannable(agent.model(), x, target)) sweep_.push(x, focus(agent, x, target));
    seedAround(agent, c);
}

// A received policy value changed p{.|x}: V(x)'s backup is stale by about the action's TD error.
void PrioritizedPlanner::policyValueReceived(DynaAgent& agent, int x, Action a) {
    const int target = agent.targetIndex();
    if (x == target) return;
    const float p = std::abs(agent.tdError(x, a, target));
    if (p > threshold_) sweep_.push(x, p);
}

// Every known state whose backup differs from its value, by that difference (after turning
// round: the old priorities belonged to the other evaluation, and the transformed policy and the
// new reward make every backup of this leg's evaluation stale; one pass, O(n log n)).
void PrioritizedPlanner::seedEverywhere(DynaAgent& agent) {
    sweep_.clear();
    const int target = agent.targetIndex();
    const DynaParameters& params = agent.parameters();
    const WorldModel& model = agent.model();
    const PolicyTable& policy = agent.policy();
    const std::vector<float>& v = agent.currentEvaluation();
    const float gamma = static_cast<float>(params.gamma);
    const float cost = -static_cast<float>(params.stepCost);
    for (int x = 0; x < agent.shape().cellCount(); ++x) {
        if (!plannable(model, x, target)) continue;
        const auto pi = policy.probabilities(x);
        double backup = 0;
        for (Action a : kAllActions) {
            const int y = agent.predict(x, a);
            backup += pi[coopdyna::index(a)] *
                      (y == target ? 1.0f : cost + gamma * valueOf(model, v, y, target));
        }
        const float p = std::abs(static_cast<float>(backup) - v[x]);
        if (p > threshold_) sweep_.push(x, p);
    }
    if (target >= 0) seedAround(agent, agent.shape().cellAt(target));
}

// The goal has just become known: the forward evaluation so far valued the unknown cells at 0 (the
// pull outwards), which is not the goal's reward; it starts again from the plateau, so that the
// goal's reward spreads as a rise (unknown cells now count as free).
void PrioritizedPlanner::goalSensed(DynaAgent& agent) {
    const DynaParameters& params = agent.parameters();
    auto& v = agent.mutableEvaluation(Leg::Forward);
    if (params.stepCost > 0 && params.gamma < 1)
        std::fill(v.begin(), v.end(), static_cast<float>(-params.stepCost / (1.0 - params.gamma)));
    if (agent.leg() == Leg::Forward) seedEverywhere(agent);
}

// A team-mate's goal: the unknown cells join the model.
void PrioritizedPlanner::goalReceived(DynaAgent& agent) {
    if (agent.leg() == Leg::Forward) seedEverywhere(agent);
}

// The K hypothetical steps: first the state the robot stands in (its next decision), then the
// states with the highest priority; each popped state gets one full backup, and its predecessors
// are queued by the size of the change. A full backup updates all four actions, so it counts as
// four of the K steps (K = 100: 25 backups). An empty queue ends the planning early: every backup
// is then within the threshold of its value, and there is nothing to learn from the model.
void PrioritizedPlanner::plan(DynaAgent& agent, Random& /*rng*/, int steps) {
    const int target = agent.targetIndex();
    int k = 0;
    if (steps > 0) {
        const int here = agent.shape().indexOf(agent.position());
        queuePredecessors(agent, here, sweepState(agent, here, target), target);
        k += kActionCount;
    }
    for (; k < steps; k += kActionCount) {
        int x = 0;
        if (!sweep_.pop(x)) break;
        queuePredecessors(agent, x, sweepState(agent, x, target), target);
    }
}

PlannerInfo prioritizedPlannerInfo() {
    PlannerInfo info;
    info.name = kPrioritizedName;
    info.title = "Prioritized sweeping";
    info.help = "Dyna-PI with prioritized sweeping (Moore & Atkeson 1993) for the K updates";
    info.parameters = {policyParameter(), focusParameter(), thresholdParameter()};
    info.projectPreset = true; // the project's best (docs/planners.md, "The project's default")
    info.make = [](const DynaParameters& params) -> std::unique_ptr<Planner> {
        const PluginOptions& o = params.plannerOptions;
        return std::make_unique<PrioritizedPlanner>(
            optionText(o, policyParameter()) == "td" ? PrioritizedPlanner::Policy::Td
                                                     : PrioritizedPlanner::Policy::Values,
            optionText(o, focusParameter()) == "robot" ? PrioritizedPlanner::Focus::Robot
                                                       : PrioritizedPlanner::Focus::None,
            optionNumber(o, thresholdParameter()));
    };
    return info;
}

} // namespace coopdyna
