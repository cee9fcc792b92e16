#include "cli/LearnerOptions.h"

#include "cli/CliSupport.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace coopdyna::cli {

QList<QCommandLineOption> learnerOptions() {
    return {
        {"rules",
         "paper (the paper as written) or project (default): the preset of every rule below; "
         "options given as well override it (docs/paper-fidelity.md).",
         "RULES"},
        {"planner",
         "dyna-pi (the paper), dyna-q (Sutton & Barto 8.1) or prioritized (default dyna-pi).",
         "PLANNER"},
        {"epsilon", "dyna-q: exploration rate (default 0.1).", "E"},
        {"alpha", "Policy step size (default 4; dyna-q 0.1).", "A"},
        {"beta", "Evaluation step size (default 0.1).", "B"},
        {"gamma",
         "Discount, or auto: 1 - 1/(rows + cols) of the maze, at least 0.9 (project auto, paper "
         "0.9; dyna-q 0.95).",
         "G"},
        {"step-cost",
         "Cost of a step that does not reach the target (project 0.01, paper 0; dyna-q 0).", "C"},
        {"policy-limit", "Bound on |w[x][a]|, or none (project 8, paper none).", "W"},
        {"revisit-scale",
         "Revisit rule: n-th decision in a cell uses temperature max(1, n/SCALE); 0 is off "
         "(project 4, paper 0).",
         "SCALE"},
        {"dead-ends",
         "keep (known dead ends keep their values in the transformation; project) or transform "
         "(the transformation everywhere; paper).",
         "RULE"},
        {"transform-dead-ends", "The same as --dead-ends transform."},
        {"sharing",
         "oriented (back-leg values re-keyed to goal-directed and deferred while the receiver is "
         "on its back leg; project) or paper (w[x][a] sent as it is, averaged in at once).",
         "RULE"},
        {"mark-free-on-receipt",
         "on (a received policy value marks its cell free in the receiver's map; project) or off "
         "(paper).",
         "ON|OFF"},
        {"sweep-policy",
         "prioritized: values (a backup sets the policy row from the action values, a bumped "
         "obstacle seeds its neighbours; project) or td (Dyna-PI's accumulated policy step; "
         "paper).",
         "RULE"},
        {"sweep-focus",
         "prioritized: none (the highest priority anywhere; both presets) or robot (while the "
         "goal is unknown, a priority is divided by 1 + d / 4, d the distance to the robot).",
         "RULE"},
        {"planning",
         "fixed (exactly K hypothetical steps per real step; both presets) or auto (the rig "
         "only: each robot plans on the planning thread until its next decision is due, at "
         "least K, at most --planning-cap).",
         "MODE"},
        {"free-space",
         "dyna-pi: once a leg's target is known, plan the unseen cells like free ones (the "
         "free-space assumption): auto (with --planning auto only; project), on, or off (paper).",
         "RULE"},
        {"planning-cap",
         "planning auto: most hypothetical steps per robot between two decisions (default "
         "100000).",
         "N"},
        {"deadlock", "Deadlock rule: yield (project) or random (the paper's).", "RULE"},
        {"deadlock-events",
         "Which clashes call the rule: extended (also a step into a robot that stays, and rings; "
         "project) or paper (same cell or a swap only).",
         "EVENTS"},
    };
}

namespace {

template <typename T, typename Parse>
void choice(const QCommandLineParser& p, const char* name, const char* allowed, Parse parse,
            T& out) {
    if (!p.isSet(name)) return;
    const std::string text = p.value(name).toStdString();
    const auto v = parse(text);
    if (!v) throw BadInput(std::string("--") + name + ": '" + text + "' is not " + allowed);
    out = *v;
}

std::optional<bool> onOff(const std::string& text) {
    if (text == "on") return true;
    if (text == "off") return false;
    return std::nullopt;
}

std::string number(double v) {
    if (std::isinf(v)) return "none";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

} // namespace

void applyLearnerOptions(const QCommandLineParser& p, ExperimentConfig& config) {
    RulesPreset rules = RulesPreset::Project;
    choice(p, "rules", "paper or project", rulesPresetFromName, rules);
    const int planningSteps = config.params.planningSteps;
    applyRulesPreset(rules, config);
    config.params.planningSteps = planningSteps;
    DynaParameters& params = config.params;
    choice(p, "planner", "dyna-pi, dyna-q or prioritized", plannerFromName, params.planner);
    auto real = [&](const char* name, double& out) {
        if (p.isSet(name)) out = doubleOption(p, name);
    };
    real("epsilon", params.epsilon);
    real("alpha", params.alpha);
    real("beta", params.beta);
    if (p.isSet("gamma")) {
        params.autoGamma = p.value("gamma") == "auto";
        if (!params.autoGamma) params.gamma = doubleOption(p, "gamma");
    }
    real("step-cost", params.stepCost);
    if (params.planner == PlannerKind::DynaQ) {
        // The textbook's settings unless given: alpha 0.1, gamma 0.95, reward only at the goal.
        if (!p.isSet("alpha")) params.alpha = 0.1;
        if (!p.isSet("gamma")) {
            params.gamma = 0.95;
            params.autoGamma = false;
        }
        if (!p.isSet("step-cost")) params.stepCost = 0.0;
    }
    if (p.isSet("policy-limit")) {
        const QString text = p.value("policy-limit");
        params.policyLimit = text == "none" ? std::numeric_limits<double>::infinity()
                                            : doubleOption(p, "policy-limit");
        if (!(params.policyLimit > 0))
            throw BadInput("--policy-limit: must be positive, or none for no bound");
    }
    real("revisit-scale", params.revisitScale);
    auto deadEnds = [](const std::string& t) -> std::optional<bool> {
        if (t == "keep") return true;
        if (t == "transform") return false;
        return std::nullopt;
    };
    choice(p, "dead-ends", "keep or transform", deadEnds, params.keepDeadEnds);
    if (p.isSet("transform-dead-ends")) {
        if (p.isSet("dead-ends") && params.keepDeadEnds)
            throw BadInput("--transform-dead-ends contradicts --dead-ends keep");
        params.keepDeadEnds = false;
    }
    choice(p, "sharing", "oriented or paper", sharingRuleFromName, params.sharing);
    choice(p, "mark-free-on-receipt", "on or off", onOff, params.markFreeOnReceipt);
    choice(p, "sweep-policy", "values or td", sweepPolicyFromName, params.sweepPolicy);
    choice(p, "sweep-focus", "none or robot", sweepFocusFromName, params.sweepFocus);
    choice(p, "planning", "fixed or auto", planningModeFromName, config.planning);
    if (p.isSet("planning-cap")) {
        if (config.planning != PlanningMode::Auto)
            throw BadInput("--planning-cap: only with --planning auto");
        config.planningCap = integerOption(p, "planning-cap", 1, 1000000000);
    }
    choice(p, "free-space", "auto, on or off", freeSpaceRuleFromName, config.freeSpace);
    choice(p, "deadlock", "yield or random", deadlockRuleFromName, config.deadlock);
    choice(p, "deadlock-events", "extended or paper", deadlockEventsFromName,
           config.deadlockEvents);
}

ExperimentConfig resolvedRules(ExperimentConfig config, const Maze& maze) {
    if (config.params.autoGamma) config.params.gamma = autoDiscount(maze.rows(), maze.cols());
    return config;
}

std::string describeRules(const ExperimentConfig& c) {
    const DynaParameters& p = c.params;
    return std::string("planner ") + plannerName(p.planner) + " alpha " + number(p.alpha) +
           " beta " + number(p.beta) + " gamma " + number(p.gamma) +
           (p.autoGamma ? " (auto)" : "") + " planning-steps " + std::to_string(p.planningSteps) +
           " step-cost " + number(p.stepCost) + " policy-limit " + number(p.policyLimit) +
           " revisit-scale " + number(p.revisitScale) + " dead-ends " +
           (p.keepDeadEnds ? "keep" : "transform") + " sharing " + sharingRuleName(p.sharing) +
           " mark-free-on-receipt " + (p.markFreeOnReceipt ? "on" : "off") + " deadlock " +
           deadlockRuleName(c.deadlock) + " deadlock-events " +
           deadlockEventsName(c.deadlockEvents) +
           (p.planner == PlannerKind::Prioritized
                ? std::string(" sweep-policy ") + sweepPolicyName(p.sweepPolicy)
                : std::string()) +
           // Only where it was asked for: the presets' line is as before the option.
           (p.planner == PlannerKind::Prioritized && p.sweepFocus != SweepFocus::None
                ? std::string(" sweep-focus ") + sweepFocusName(p.sweepFocus)
                : std::string()) +
           (c.planning == PlanningMode::Auto
                ? " planning auto planning-cap " + std::to_string(c.planningCap)
                : std::string()) +
           // Only where it acts or was asked for: a fixed-K run's line is as before the rule.
           (p.planner == PlannerKind::DynaPi &&
                    (c.planning == PlanningMode::Auto || c.freeSpace == FreeSpaceRule::On)
                ? std::string(" free-space ") + freeSpaceRuleName(c.freeSpace) +
                      (c.freeSpace == FreeSpaceRule::Auto ? " (on)" : "")
                : std::string());
}

} // namespace coopdyna::cli
