// The learning parameters of one robot's Dyna-PI agent (paper, section 4, and the README).
#pragma once

#include <optional>
#include <string>

namespace coopdyna {

// How a robot learns and spends its K hypothetical steps (docs/planners.md).
enum class PlannerKind {
    DynaPi,      // the paper: policy w and evaluation V (TD), Boltzmann choice, uniform planning
    DynaQ,       // Sutton & Barto, Example 8.1: Q-learning, epsilon-greedy, uniform planning
    Prioritized, // Dyna-PI with prioritized sweeping (Moore & Atkeson 1993) for the K updates
};

const char* plannerName(PlannerKind kind);
std::optional<PlannerKind> plannerFromName(const std::string& name);

// How a full backup of prioritized sweeping moves the policy row (docs/planners.md, "Exploring
// before the goal is known").
enum class SweepPolicy {
    // Project: the row is set from the action values, w_a = max(0, limit + (alpha / c) (q_a -
    // max_b q_b)) (eq. (1) over the action values measured in step costs), and an obstacle the
    // robot bumps into seeds the sweep at its neighbours, as a received one does.
    Values,
    // Dyna-PI's policy step for every action, w_a += (alpha / c) (q_a - V(x)), clamped to the
    // limit (the rule of the paper's TD update); a bumped obstacle queues only the robot's cell.
    Td,
};
const char* sweepPolicyName(SweepPolicy rule);
std::optional<SweepPolicy> sweepPolicyFromName(const std::string& name);

// Which queued states the prioritized planner backs up first while the leg's target is unknown
// (docs/planners.md, "Where the budget goes while exploring").
enum class SweepFocus {
    // Both presets: the highest priority anywhere (Moore & Atkeson 1993).
    None,
    // While the target is unknown a priority is divided by 1 + d / 4, d the Manhattan distance
    // from the queued state to the robot when it is queued: the budget goes to the states the
    // robot's next decisions read.
    Robot,
};
const char* sweepFocusName(SweepFocus rule);
std::optional<SweepFocus> sweepFocusFromName(const std::string& name);

enum class SharingRule { Oriented, Paper };
const char* sharingRuleName(SharingRule rule);
std::optional<SharingRule> sharingRuleFromName(const std::string& name);

struct DynaParameters {
    PlannerKind planner = PlannerKind::DynaPi;
    double epsilon = 0.1;            // dyna-q: exploration rate
    double priorityThreshold = 1e-4; // prioritized: smallest |TD error| worth queueing
    double alpha = 4.0;              // policy step size: w[x][a] += alpha * delta
    double beta = 0.1;               // evaluation step size: V(x) += beta * delta
    double gamma = 0.9;              // discount
    // The front ends' default (`--gamma auto`): the executor sets gamma = autoDiscount(maze).
    bool autoGamma = false;
    int planningSteps = 100; // K hypothetical steps after every real step
    double stepCost = 0.01;  // reward -stepCost for every step that does not reach the target
    // |w[x][a]| <= policyLimit (docs/learning-rules.md, "traps"); infinity: no bound (the paper).
    double policyLimit = 8.0;
    // Real decisions in a cell already decided in n times this leg use eq. (1) at temperature
    // max(1, n / revisitScale); 0 turns the rule off (docs/learning-rules.md, "traps").
    double revisitScale = 4.0;
    // The transformation leaves the dead-end branches the map knows completely as they are (a way
    // out of a dead end is right in both directions); false: the paper's scheme everywhere.
    bool keepDeadEnds = true;
    // Section 2.3's sharing (docs/team-rules.md, "orientation"). Oriented (project): a back-leg
    // value travels as its transformation partner, and a receiver on its back leg keeps what it
    // gets until it turns round at home. Paper: the sender sends w[x][a] as it is after every real
    // step, and the receiver averages it into its table at once, whatever its leg.
    SharingRule sharing = SharingRule::Oriented;
    // A received policy value marks its cell free in the receiver's map (the sender stood there),
    // so hypothetical steps may start there (project); false: the map learns only the obstacles
    // and goals the paper's messages name.
    bool markFreeOnReceipt = true;
    // Prioritized planner only: how a full backup sets the policy (above).
    SweepPolicy sweepPolicy = SweepPolicy::Values;
    // Prioritized planner only: which states a sweep backs up first while exploring (above).
    SweepFocus sweepFocus = SweepFocus::None;
    // Dyna-PI's uniform planning: once the leg's target is known, the cells the robot has not seen
    // are planned from like known free ones (the free-space assumption, which the prioritized
    // planner always makes), so a route through them is valued as if it were open; false: they
    // are never planned from and stay worth 0 (the paper). The executor sets it from
    // ExperimentConfig::freeSpace (docs/planners.md, "Planning that fills the drive time").
    bool freeSpace = false;
};

// The discount chosen from the maze's size: 1 - 1 / (rows + cols), at least 0.9 (the paper's).
// Its horizon 1 / (1 - gamma) is then the maze's Manhattan extent, so the goal's reward is still
// above the step cost's plateau at the far end of the maze (docs/planners.md).
inline double autoDiscount(int rows, int cols) {
    const double g = 1.0 - 1.0 / static_cast<double>(rows + cols);
    return g > 0.9 ? g : 0.9;
}

// The two directions of the symmetric algorithm (section 2.2): each has its own evaluation.
enum class Leg { Forward = 0, Back = 1 };

constexpr const char* legName(Leg leg) {
    return leg == Leg::Forward ? "forward" : "back";
}

} // namespace coopdyna
