#include "experiment/ExperimentConfig.h"

#include "grid/Maze.h"
#include "names/NameTable.h"
#include "planners/PlannerRegistry.h"
#include "random/Random.h"

#include <cmath>
#include <limits>

namespace coopdyna {

namespace {

constexpr NameTable<ExperimentMode, 3> kModes({{{ExperimentMode::Dyna, "dyna"},
                                                {ExperimentMode::Symmetric, "symmetric"},
                                                {ExperimentMode::Cooperative, "cooperative"}}});
constexpr NameTable<DeadlockEvents, 2>
    kDeadlockEvents({{{DeadlockEvents::Extended, "extended"}, {DeadlockEvents::Paper, "paper"}}});
constexpr NameTable<PlanningMode, 2>
    kPlanningModes({{{PlanningMode::Fixed, "fixed"}, {PlanningMode::Auto, "auto"}}});
constexpr NameTable<FreeSpaceRule, 3> kFreeSpaceRules(
    {{{FreeSpaceRule::Auto, "auto"}, {FreeSpaceRule::On, "on"}, {FreeSpaceRule::Off, "off"}}});
constexpr NameTable<RulesPreset, 2>
    kRulesPresets({{{RulesPreset::Paper, "paper"}, {RulesPreset::Project, "project"}}});

} // namespace

const char* modeName(ExperimentMode mode) {
    return kModes.name(mode);
}

std::optional<ExperimentMode> modeFromName(const std::string& name) {
    return kModes.value(name);
}

const char* deadlockEventsName(DeadlockEvents events) {
    return kDeadlockEvents.name(events);
}

std::optional<DeadlockEvents> deadlockEventsFromName(const std::string& name) {
    return kDeadlockEvents.value(name);
}

const char* planningModeName(PlanningMode mode) {
    return kPlanningModes.name(mode);
}

std::optional<PlanningMode> planningModeFromName(const std::string& name) {
    return kPlanningModes.value(name);
}

const char* freeSpaceRuleName(FreeSpaceRule rule) {
    return kFreeSpaceRules.name(rule);
}

std::optional<FreeSpaceRule> freeSpaceRuleFromName(const std::string& name) {
    return kFreeSpaceRules.value(name);
}

const char* rulesPresetName(RulesPreset rules) {
    return kRulesPresets.name(rules);
}

std::optional<RulesPreset> rulesPresetFromName(const std::string& name) {
    return kRulesPresets.value(name);
}

bool freeSpaceFor(const ExperimentConfig& c) {
    return c.freeSpace == FreeSpaceRule::On ||
           (c.freeSpace == FreeSpaceRule::Auto && c.planning == PlanningMode::Auto);
}

void applyRulesPreset(RulesPreset rules, ExperimentConfig& c) {
    const bool paper = rules == RulesPreset::Paper;
    DynaParameters& p = c.params;
    p.planner = presetPlanner(paper); // paper: Dyna-PI; project: prioritized (docs/planners.md)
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
    applyPlannerPreset(p, paper); // every planner's own parameters (docs/planners.md)
    c.deadlockEvents = paper ? DeadlockEvents::Paper : DeadlockEvents::Extended;
    c.deadlock = presetDeadlockRule(paper);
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
    if (!findDeadlockRule(c.deadlock))
        return "deadlock rule '" + c.deadlock + "' is not " + deadlockRuleNames();
    const PlannerInfo* planner = findPlanner(c.params.planner);
    if (!planner) return "planner '" + c.params.planner + "' is not " + plannerNames();
    for (const auto& [key, value] : c.params.plannerOptions.entries()) {
        const PluginParameter* declared = findParameter(plannerParameters(), key);
        if (!declared) return "no planner has a parameter '" + key + "'";
        if (auto problem = parameterError(*declared, value)) return key + ": " + *problem;
    }
    if (planner->check)
        if (auto problem = planner->check(c.params)) return problem;
    if (!finite(c.loss) || c.loss < 0 || c.loss > 1) return "loss must be a probability in [0, 1]";
    if (!finite(c.noise) || c.noise < 0) return "noise must be a non-negative standard deviation";
    if (c.maxSteps < 1) return "max steps must be at least 1";
    if (c.planning == PlanningMode::Auto &&
        (c.planningCap < c.params.planningSteps || c.planningCap > 1000000000L))
        return "the planning cap must be at least the planning steps K and at most 1000000000";
    if (c.stepBudget < 0) return "the step budget must be 0 (none) or positive";
    for (std::size_t i = 0; i < c.changes.size(); ++i) {
        if (c.changes[i].step < 0) return "a change's step must not be negative";
        if (i > 0 && c.changes[i].step < c.changes[i - 1].step)
            return "changes must be given in order of their steps (" +
                   std::to_string(c.changes[i].step) + " after " +
                   std::to_string(c.changes[i - 1].step) + ")";
    }
    return std::nullopt;
}

std::uint64_t runSeed(std::uint64_t seed, int run) {
    return mixSeed(seed, static_cast<std::uint64_t>(run));
}

} // namespace coopdyna
