#include "experiment/ExperimentConfig.h"

#include "grid/Maze.h"
#include "random/Random.h"

#include <cmath>
#include <limits>

namespace coopdyna {

const char* modeName(ExperimentMode mode) {
    switch (mode) {
    case ExperimentMode::Dyna:
        return "dyna";
    case ExperimentMode::Symmetric:
        return "symmetric";
    case ExperimentMode::Cooperative:
        return "cooperative";
    }
    return "?";
}

std::optional<ExperimentMode> modeFromName(const std::string& name) {
    for (auto m : {ExperimentMode::Dyna, ExperimentMode::Symmetric, ExperimentMode::Cooperative})
        if (name == modeName(m)) return m;
    return std::nullopt;
}

const char* deadlockRuleName(DeadlockRule rule) {
    return rule == DeadlockRule::Yield ? "yield" : "random";
}

std::optional<DeadlockRule> deadlockRuleFromName(const std::string& name) {
    if (name == "yield") return DeadlockRule::Yield;
    if (name == "random") return DeadlockRule::Random;
    return std::nullopt;
}

const char* deadlockEventsName(DeadlockEvents events) {
    return events == DeadlockEvents::Paper ? "paper" : "extended";
}

std::optional<DeadlockEvents> deadlockEventsFromName(const std::string& name) {
    if (name == "paper") return DeadlockEvents::Paper;
    if (name == "extended") return DeadlockEvents::Extended;
    return std::nullopt;
}

const char* planningModeName(PlanningMode mode) {
    return mode == PlanningMode::Auto ? "auto" : "fixed";
}

std::optional<PlanningMode> planningModeFromName(const std::string& name) {
    if (name == "auto") return PlanningMode::Auto;
    if (name == "fixed") return PlanningMode::Fixed;
    return std::nullopt;
}

const char* freeSpaceRuleName(FreeSpaceRule rule) {
    switch (rule) {
    case FreeSpaceRule::Auto:
        return "auto";
    case FreeSpaceRule::On:
        return "on";
    case FreeSpaceRule::Off:
        return "off";
    }
    return "?";
}

std::optional<FreeSpaceRule> freeSpaceRuleFromName(const std::string& name) {
    for (auto r : {FreeSpaceRule::Auto, FreeSpaceRule::On, FreeSpaceRule::Off})
        if (name == freeSpaceRuleName(r)) return r;
    return std::nullopt;
}

bool freeSpaceFor(const ExperimentConfig& c) {
    return c.freeSpace == FreeSpaceRule::On ||
           (c.freeSpace == FreeSpaceRule::Auto && c.planning == PlanningMode::Auto);
}

const char* rulesPresetName(RulesPreset rules) {
    return rules == RulesPreset::Paper ? "paper" : "project";
}

std::optional<RulesPreset> rulesPresetFromName(const std::string& name) {
    if (name == "paper") return RulesPreset::Paper;
    if (name == "project") return RulesPreset::Project;
    return std::nullopt;
}

void applyRulesPreset(RulesPreset rules, ExperimentConfig& c) {
    const bool paper = rules == RulesPreset::Paper;
    DynaParameters& p = c.params;
    p.planner = PlannerKind::DynaPi;
    p.alpha = 4.0; // section 4: alpha 4, beta 0.1, gamma 0.9, 100 hypothetical steps
    p.beta = 0.1;
    p.gamma = 0.9;
    p.autoGamma = !paper; // project: gamma from the maze's size (docs/planners.md)
    p.planningSteps = 100;
    p.stepCost = paper ? 0.0 : 0.01;
    p.policyLimit = paper ? std::numeric_limits<double>::infinity() : 8.0;
    p.revisitScale = paper ? 0.0 : 4.0;
    p.keepDeadEnds = !paper;
    p.sharing = paper ? SharingRule::Paper : SharingRule::Oriented;
    p.markFreeOnReceipt = !paper;
    p.sweepPolicy = paper ? SweepPolicy::Td : SweepPolicy::Values;
    p.sweepFocus = SweepFocus::None; // both presets (docs/planners.md)
    c.deadlockEvents = paper ? DeadlockEvents::Paper : DeadlockEvents::Extended;
    c.deadlock = paper ? DeadlockRule::Random : DeadlockRule::Yield;
    c.planning = PlanningMode::Fixed;
    c.freeSpace = paper ? FreeSpaceRule::Off : FreeSpaceRule::Auto;
}

std::optional<std::string> validate(const ExperimentConfig& c) {
    auto finite = [](double v) { return std::isfinite(v); };
    if (c.robots < 1 || c.robots > kMaxRobots) return "robots must be 1..64";
    if (c.mode != ExperimentMode::Cooperative && c.robots != 1)
        return std::string("mode ") + modeName(c.mode) +
               " runs one robot; use --mode cooperative for a team";
    if (c.trials < 1 || c.trials > 1000000) return "trials must be 1..1000000";
    if (c.runs < 1 || c.runs > 1000000) return "runs must be 1..1000000";
    if (c.params.planningSteps < 0 || c.params.planningSteps > 1000000)
        return "planning steps must be 0..1000000";
    if (!finite(c.params.alpha) || c.params.alpha <= 0) return "alpha must be a positive number";
    if (!finite(c.params.beta) || c.params.beta <= 0 || c.params.beta > 1)
        return "beta must be in (0, 1]";
    if (!finite(c.params.gamma) || c.params.gamma < 0 || c.params.gamma > 1)
        return "gamma must be in [0, 1]";
    if (!finite(c.params.stepCost) || c.params.stepCost < 0 || c.params.stepCost >= 1)
        return "step cost must be in [0, 1)";
    if (std::isnan(c.params.policyLimit) || c.params.policyLimit <= 0)
        return "policy limit must be positive (or none)";
    if (!finite(c.params.revisitScale) || c.params.revisitScale < 0)
        return "revisit scale must be 0 (off) or positive";
    if (!finite(c.params.epsilon) || c.params.epsilon < 0 || c.params.epsilon > 1)
        return "epsilon must be in [0, 1]";
    // Q-learning's step Q = (1 - alpha) Q + alpha (r + gamma max Q') is a convex combination only
    // for alpha <= 1; above it each update overshoots (alpha 4: the error times -3) and without a
    // bound the values reach infinity, then NaN, within a few hundred steps (docs/planners.md).
    if (c.params.planner == PlannerKind::DynaQ && c.params.alpha > 1 &&
        !finite(c.params.policyLimit))
        return "dyna-q with alpha above 1 needs a policy limit: without one its Q values grow "
               "to infinity (give --policy-limit W or --alpha at most 1)";
    if (!finite(c.loss) || c.loss < 0 || c.loss > 1) return "loss must be a probability in [0, 1]";
    if (!finite(c.noise) || c.noise < 0) return "noise must be a non-negative standard deviation";
    if (c.maxSteps < 1) return "max steps must be at least 1";
    if (c.planning == PlanningMode::Auto &&
        (c.planningCap < c.params.planningSteps || c.planningCap > 1000000000L))
        return "the planning cap must be at least the planning steps K and at most 1000000000";
    return std::nullopt;
}

std::uint64_t runSeed(std::uint64_t seed, int run) {
    return mixSeed(seed, static_cast<std::uint64_t>(run));
}

} // namespace coopdyna
