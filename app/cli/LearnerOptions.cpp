#include "cli/LearnerOptions.h"

#include "cli/CliSupport.h"
#include "names/NameTable.h"
#include "planners/PlannerRegistry.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace coopdyna::cli {

namespace {

// --planner and every registered planner's own parameters (PlannerRegistry): their names, keys,
// defaults and help come from the planners' declarations.
QList<QCommandLineOption> plannerOptions() {
    QString help = QString::fromStdString(plannerNames() + " (default " + presetPlanner(false) +
                                          "; --rules paper: " + presetPlanner(true) + ")");
    for (const PlannerInfo& info : registeredPlanners()) {
        help += QString::fromStdString("; " + info.name + ": " + info.help);
        if (!info.learningDefaults.empty()) {
            help += " (defaults";
            for (const auto& [key, value] : info.learningDefaults)
                help += QString(" %1 %2").arg(QString::fromStdString(key)).arg(value);
            help += ")";
        }
    }
    QList<QCommandLineOption> out{{"planner", help + ".", "PLANNER"}};
    for (const PluginParameter& parameter : plannerParameters())
        out.append({QString::fromStdString(parameter.key), QString::fromStdString(parameter.help),
                    QString::fromStdString(parameter.key).toUpper()});
    return out;
}

// --free-space's help, naming the planners it acts on (PlannerInfo::plansFreeSpace).
QString freeSpaceHelp() {
    std::string planners;
    for (const PlannerInfo& info : registeredPlanners())
        if (info.plansFreeSpace) planners += (planners.empty() ? "" : ", ") + info.name;
    return QString::fromStdString(
        planners + ": once a leg's target is known, plan the unseen cells like free ones (the "
                   "free-space assumption): auto (with --planning auto only; project), on, or off "
                   "(paper).");
}

// --deadlock's help: every registered rule and the presets' (DeadlockRuleRegistry).
QString deadlockHelp() {
    std::vector<std::string> rules;
    for (const DeadlockRuleInfo& r : registeredDeadlockRules())
        rules.push_back(r.name + " (" + r.help + (r.projectPreset ? "; project" : "") +
                        (r.paperPreset ? "; paper" : "") + ")");
    return QString::fromStdString("Deadlock rule: " + joinNames(rules) + ".");
}

} // namespace

QList<QCommandLineOption> learnerOptions() {
    const QList<QCommandLineOption> rules{
        {"rules",
         "paper (the paper as written) or project (default): the preset of every rule below; "
         "options given as well override it (docs/paper-fidelity.md).",
         "RULES"}};
    return rules + plannerOptions() +
           QList<QCommandLineOption>{
               {"alpha", "Policy step size (default 4, or the planner's own: see --planner).", "A"},
               {"beta", "Evaluation step size (default 0.1).", "B"},
               {"gamma",
                "Discount, or auto: 1 - 1/(rows + cols) of the maze, at least 0.9 (project auto, "
                "paper "
                "0.9; or the planner's own).",
                "G"},
               {"step-cost",
                "Cost of a step that does not reach the target (project 0.01, paper 0; or the "
                "planner's "
                "own).",
                "C"},
               {"policy-limit", "Bound on |w[x][a]|, or none (project 8, paper none).", "W"},
               {"revisit-scale",
                "Revisit rule: n-th decision in a cell uses temperature max(1, n/SCALE); 0 is off "
                "(project 4, paper 0).",
                "SCALE"},
               {"dead-ends",
                "keep (known dead ends keep their values in the transformation; project) or "
                "transform "
                "(the transformation everywhere; paper).",
                "RULE"},
               {"transform-dead-ends", "The same as --dead-ends transform."},
               {"sharing",
                "oriented (back-leg values re-keyed to goal-directed and deferred while the "
                "receiver is "
                "on its back leg; project) or paper (w[x][a] sent as it is, averaged in at once).",
                "RULE"},
               {"mark-free-on-receipt",
                "on (a received policy value marks its cell free in the receiver's map; project) "
                "or off "
                "(paper).",
                "ON|OFF"},
               {"planning",
                "fixed (exactly K hypothetical steps per real step; both presets) or auto (the rig "
                "only: each robot plans on the planning thread until its next decision is due, at "
                "least K, at most --planning-cap).",
                "MODE"},
               {"free-space", freeSpaceHelp(), "RULE"},
               {"planning-cap",
                "planning auto: most hypothetical steps per robot between two decisions (default "
                "100000).",
                "N"},
               {"deadlock", deadlockHelp(), "RULE"},
               {"deadlock-events",
                "Which clashes call the rule: extended (also a step into a robot that stays, and "
                "rings; "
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
    if (p.isSet("planner")) {
        const std::string name = p.value("planner").toStdString();
        if (!findPlanner(name))
            throw BadInput("--planner: '" + name + "' is not " + plannerNames());
        params.planner = name;
    }
    for (const PluginParameter& parameter : plannerParameters()) {
        const QString key = QString::fromStdString(parameter.key);
        if (!p.isSet(key)) continue;
        const std::string text = p.value(key).toStdString();
        if (auto problem = parameterError(parameter, text))
            throw BadInput("--" + parameter.key + ": " + *problem);
        params.plannerOptions.set(parameter.key, canonicalValue(parameter, text));
    }
    auto real = [&](const char* name, double& out) {
        if (p.isSet(name)) out = doubleOption(p, name);
    };
    real("alpha", params.alpha);
    real("beta", params.beta);
    if (p.isSet("gamma")) {
        params.autoGamma = p.value("gamma") == "auto";
        if (!params.autoGamma) params.gamma = doubleOption(p, "gamma");
    }
    real("step-cost", params.stepCost);
    // The planner's own starting values (Dyna-Q: the textbook's) where none are given.
    std::vector<std::string> given;
    for (const char* key : {"alpha", "gamma", "step-cost"})
        if (p.isSet(key)) given.emplace_back(key);
    applyPlannerDefaults(params, given);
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
    choice(p, "planning", "fixed or auto", planningModeFromName, config.planning);
    if (p.isSet("planning-cap")) {
        if (config.planning != PlanningMode::Auto)
            throw BadInput("--planning-cap: only with --planning auto");
        config.planningCap = integerOption(p, "planning-cap", 1, 1000000000);
    }
    choice(p, "free-space", "auto, on or off", freeSpaceRuleFromName, config.freeSpace);
    if (p.isSet("deadlock")) {
        const std::string name = p.value("deadlock").toStdString();
        if (!findDeadlockRule(name))
            throw BadInput("--deadlock: '" + name + "' is not " + deadlockRuleNames());
        config.deadlock = name;
    }
    choice(p, "deadlock-events", "extended or paper", deadlockEventsFromName,
           config.deadlockEvents);
}

ExperimentConfig resolvedRules(ExperimentConfig config, const Maze& maze) {
    if (config.params.autoGamma) config.params.gamma = autoDiscount(maze.rows(), maze.cols());
    return config;
}

std::string describeRules(const ExperimentConfig& c) {
    const DynaParameters& p = c.params;
    const PlannerInfo* planner = findPlanner(p.planner);
    std::string own; // the planner's parameters, as each declares (the presets' line as before)
    if (planner)
        for (const PluginParameter& parameter : planner->parameters) {
            const std::string& value = optionText(p.plannerOptions, parameter);
            if (parameter.described == PluginParameter::Described::Always ||
                (parameter.described == PluginParameter::Described::WhenChanged &&
                 value != parameter.projectValue))
                own += " " + parameter.key + " " + value;
        }
    return std::string("planner ") + p.planner + " alpha " + number(p.alpha) + " beta " +
           number(p.beta) + " gamma " + number(p.gamma) + (p.autoGamma ? " (auto)" : "") +
           " planning-steps " + std::to_string(p.planningSteps) + " step-cost " +
           number(p.stepCost) + " policy-limit " + number(p.policyLimit) + " revisit-scale " +
           number(p.revisitScale) + " dead-ends " + (p.keepDeadEnds ? "keep" : "transform") +
           " sharing " + sharingRuleName(p.sharing) + " mark-free-on-receipt " +
           (p.markFreeOnReceipt ? "on" : "off") + " deadlock " + c.deadlock + " deadlock-events " +
           deadlockEventsName(c.deadlockEvents) + own +
           (c.planning == PlanningMode::Auto
                ? " planning auto planning-cap " + std::to_string(c.planningCap)
                : std::string()) +
           // Only where it acts or was asked for: a fixed-K run's line is as before the rule.
           (planner && planner->plansFreeSpace &&
                    (c.planning == PlanningMode::Auto || c.freeSpace == FreeSpaceRule::On)
                ? std::string(" free-space ") + freeSpaceRuleName(c.freeSpace) +
                      (c.freeSpace == FreeSpaceRule::Auto ? " (on)" : "")
                : std::string());
}

} // namespace coopdyna::cli
