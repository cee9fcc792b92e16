#include "cli/SweepPlan.h"

#include "cli/CliSupport.h"
#include "cli/WorldChangeOption.h"
#include "experiment/GridExecutor.h"
#include "files/JsonObjectText.h"
#include "files/LegsCsv.h"
#include "files/MazeFile.h"
#include "files/TextFileReader.h"
#include "grid/MazeGenerator.h"
#include "planners/PlannerRegistry.h"

#include <QCryptographicHash>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <cmath>
#include <functional>
#include <limits>

namespace coopdyna::cli {

namespace {

const QStringList kCoreKeys{"mazes",
                            "modes",
                            "robots",
                            "planners",
                            "trials",
                            "runs",
                            "seed",
                            "planning-steps",
                            "alpha",
                            "beta",
                            "gamma",
                            "step-cost",
                            "loss",
                            "noise",
                            "deadlock",
                            "max-steps",
                            "rules",
                            "policy-limit",
                            "revisit-scale",
                            "dead-ends",
                            "sharing",
                            "mark-free-on-receipt",
                            "deadlock-events",
                            "free-space",
                            "changes",
                            "step-budget"};

// The keys a sweep config knows: its own and every planner parameter's (PlannerRegistry).
const QStringList& knownKeys() {
    static const QStringList keys = [] {
        QStringList out = kCoreKeys;
        for (const PluginParameter& parameter : plannerParameters())
            out.append(QString::fromStdString(parameter.key));
        return out;
    }();
    return keys;
}

[[noreturn]] void fail(const QString& file, const std::string& what) {
    throw BadInput(file.toStdString() + ": " + what);
}

// A value or a list of values, as a list.
QJsonArray listOf(const QJsonValue& v) {
    if (v.isArray()) return v.toArray();
    QJsonArray a;
    a.append(v);
    return a;
}

std::vector<double> numbers(const QString& file, const QJsonObject& o, const QString& key,
                            std::vector<double> fallback) {
    if (!o.contains(key)) return fallback;
    std::vector<double> out;
    const QJsonArray a = listOf(o.value(key));
    for (int i = 0; i < a.size(); ++i) {
        if (!a[i].isDouble())
            fail(file, key.toStdString() + "[" + std::to_string(i) + "]: not a number");
        out.push_back(a[i].toDouble());
    }
    if (out.empty()) fail(file, key.toStdString() + ": empty list");
    return out;
}

std::vector<std::string> strings(const QString& file, const QJsonObject& o, const QString& key,
                                 std::vector<std::string> fallback) {
    if (!o.contains(key)) return fallback;
    std::vector<std::string> out;
    const QJsonArray a = listOf(o.value(key));
    for (int i = 0; i < a.size(); ++i) {
        if (!a[i].isString())
            fail(file, key.toStdString() + "[" + std::to_string(i) + "]: not a string");
        out.push_back(a[i].toString().toStdString());
    }
    if (out.empty()) fail(file, key.toStdString() + ": empty list");
    return out;
}

int wholeNumber(const QString& file, const std::string& what, double v, int min, int max) {
    if (v != static_cast<int>(v) || v < min || v > max)
        fail(file, what + ": must be a whole number in " + std::to_string(min) + ".." +
                       std::to_string(max));
    return static_cast<int>(v);
}

// Adds `maze` to the plan unless a maze of the same label is there; returns its index.
int addMaze(SweepPlan& plan, SweepMaze maze) {
    for (int i = 0; i < static_cast<int>(plan.mazes.size()); ++i)
        if (plan.mazes[i].label == maze.label) return i;
    plan.mazes.push_back(std::move(maze));
    return static_cast<int>(plan.mazes.size()) - 1;
}

// The jobs of one (merged) configuration object, appended to `plan`.
void expandInto(SweepPlan& plan, QCryptographicHash& hash, const QString& path, const QString& base,
                const QJsonObject& o, const std::string& variantLabel) {
    if (!o.contains("mazes")) fail(path, "'mazes' is required");
    std::vector<int> mazeIndices;
    const QJsonArray mazes = listOf(o.value("mazes"));
    for (int i = 0; i < mazes.size(); ++i) {
        const std::string where = "mazes[" + std::to_string(i) + "]";
        if (mazes[i].isString()) {
            QString file = mazes[i].toString();
            if (QFileInfo(file).isRelative() && !QFileInfo::exists(file)) file = base + "/" + file;
            const MazeLoad load = loadMazeFile(file);
            if (!load.maze) fail(path, where + ": " + load.error);
            mazeIndices.push_back(addMaze(plan, {mazes[i].toString().toStdString(), *load.maze}));
        } else if (mazes[i].isObject()) {
            const QJsonObject g = mazes[i].toObject();
            MazeGeneratorSettings s;
            const auto kind = mazeKindFromName(g.value("kind").toString("random").toStdString());
            if (!kind) fail(path, where + ".kind: not random, perfect or rooms");
            s.kind = *kind;
            s.rows =
                wholeNumber(path, where + ".rows", g.value("rows").toDouble(-1), 2, kMaxMazeSide);
            s.cols = wholeNumber(path, where + ".cols", g.value("cols").toDouble(s.rows), 2,
                                 kMaxMazeSide);
            s.density = g.value("density").toDouble(0.25);
            s.seed = static_cast<std::uint64_t>(
                wholeNumber(path, where + ".seed", g.value("seed").toDouble(1), 0, 1 << 30));
            s.robots = 16;
            if (auto problem = validate(s)) fail(path, where + ": " + *problem);
            try {
                Maze m = generateMaze(s);
                mazeIndices.push_back(addMaze(plan, {m.name(), std::move(m)}));
            } catch (const std::invalid_argument& e) {
                fail(path, where + ": " + e.what());
            }
        } else {
            fail(path, where + ": a .maze path or a generator object");
        }
    }
    if (mazeIndices.empty()) fail(path, "'mazes' is empty");

    // The rules preset first (project unless "rules" says paper); the keys given override it.
    ExperimentConfig preset;
    {
        const std::string rulesText = o.value("rules").toString("project").toStdString();
        const auto rules = rulesPresetFromName(rulesText);
        if (!rules || (o.contains("rules") && !o.value("rules").isString()))
            fail(path, "rules: '" + rulesText + "' is not paper or project");
        applyRulesPreset(*rules, preset);
        // A sweep's discount is always its "gamma" values (0.9 unless given), in both presets, so
        // the committed studies keep their meaning.
        preset.params.autoGamma = false;
    }
    const DynaParameters& pp = preset.params;
    const auto modes = strings(path, o, "modes", {"cooperative"});
    const auto robots = numbers(path, o, "robots", {2});
    const auto planners = strings(path, o, "planners", {preset.params.planner});
    const auto rules = strings(path, o, "deadlock", {preset.deadlock});
    const auto ks = numbers(path, o, "planning-steps", {100});
    const auto alphas = numbers(path, o, "alpha", {4});
    const auto betas = numbers(path, o, "beta", {0.1});
    // "auto" (alone or in the list): the discount from the maze's size, as `--gamma auto`; kept as
    // a negative marker here and resolved per maze below (the CSV's gamma column shows the value).
    std::vector<double> gammas{pp.gamma};
    if (o.contains("gamma")) {
        QJsonArray list = listOf(o.value("gamma"));
        bool withAuto = false;
        for (int i = list.size() - 1; i >= 0; --i)
            if (list[i].toString() == QLatin1String("auto")) {
                withAuto = true;
                list.removeAt(i);
            }
        QJsonObject numeric;
        if (!list.isEmpty()) numeric.insert("gamma", list);
        gammas = list.isEmpty() ? std::vector<double>{} : numbers(path, numeric, "gamma", {});
        if (withAuto) gammas.insert(gammas.begin(), -1.0);
    }
    const auto costs = numbers(path, o, "step-cost", {pp.stepCost});
    // The other rules take one value each (variants sweep them).
    auto one = [&](const char* key, const char* allowed, auto parse, auto& out) {
        if (!o.contains(key)) return;
        const QJsonValue v = o.value(key);
        const std::string text = v.isString() ? v.toString().toStdString()
                                              : (v.isBool() ? (v.toBool() ? "on" : "off") : "");
        const auto parsed = parse(text);
        if (!parsed) fail(path, std::string(key) + ": not " + allowed);
        out = *parsed;
    };
    DynaParameters rulesOf = pp;
    DeadlockEvents events = preset.deadlockEvents;
    if (o.contains("policy-limit")) {
        const QJsonValue v = o.value("policy-limit");
        if (v.isString() && v.toString() == "none")
            rulesOf.policyLimit = std::numeric_limits<double>::infinity();
        else if (v.isDouble() && v.toDouble() > 0)
            rulesOf.policyLimit = v.toDouble();
        else
            fail(path, "policy-limit: not a positive number or \"none\"");
    }
    if (o.contains("revisit-scale")) {
        if (!o.value("revisit-scale").isDouble()) fail(path, "revisit-scale: not a number");
        rulesOf.revisitScale = o.value("revisit-scale").toDouble();
    }
    one(
        "dead-ends", "keep or transform",
        [](const std::string& t) -> std::optional<bool> {
            if (t == "keep") return true;
            if (t == "transform") return false;
            return std::nullopt;
        },
        rulesOf.keepDeadEnds);
    one("sharing", "oriented or paper", sharingRuleFromName, rulesOf.sharing);
    one(
        "mark-free-on-receipt", "on or off",
        [](const std::string& t) -> std::optional<bool> {
            if (t == "on") return true;
            if (t == "off") return false;
            return std::nullopt;
        },
        rulesOf.markFreeOnReceipt);
    one("deadlock-events", "extended or paper", deadlockEventsFromName, events);
    // The planners' own parameters, one value each (a string, or a number for a numeric one).
    for (const PluginParameter& parameter : plannerParameters()) {
        const QString key = QString::fromStdString(parameter.key);
        if (!o.contains(key)) continue;
        const QJsonValue v = o.value(key);
        const std::string text = v.isString()   ? v.toString().toStdString()
                                 : v.isDouble() ? numberText(v.toDouble())
                                                : std::string("?");
        if (auto problem = parameterError(parameter, text))
            fail(path, parameter.key + ": " + *problem);
        rulesOf.plannerOptions.set(parameter.key, canonicalValue(parameter, text));
    }
    // A planner's own alpha, gamma and step cost where the config gives none (Dyna-Q: the
    // textbook's), as in every front end.
    std::vector<std::string> givenLearning;
    for (const char* key : {"alpha", "gamma", "step-cost"})
        if (o.contains(key)) givenLearning.emplace_back(key);
    FreeSpaceRule freeSpace = preset.freeSpace;
    one("free-space", "auto, on or off", freeSpaceRuleFromName, freeSpace);
    const auto losses = numbers(path, o, "loss", {0});
    const auto noises = numbers(path, o, "noise", {0});
    const int trials = wholeNumber(path, "trials", o.value("trials").toDouble(5), 1, 100000);
    const int runs = wholeNumber(path, "runs", o.value("runs").toDouble(1), 1, 100000);
    const int seed = wholeNumber(path, "seed", o.value("seed").toDouble(1), 0, 1 << 30);
    const int maxSteps =
        wholeNumber(path, "max-steps", o.value("max-steps").toDouble(100000), 1, 1000000000);
    // Scripted changes of the world ("STEP:FILE", the file found as the mazes are) and the step
    // budget: the same for every job of this object (docs/sweeps.md).
    std::vector<std::string> changeTexts;
    for (const std::string& text : strings(path, o, "changes", {})) {
        const std::size_t colon = text.find(':');
        QString file = QString::fromStdString(colon == std::string::npos ? std::string()
                                                                         : text.substr(colon + 1));
        if (!file.isEmpty() && QFileInfo(file).isRelative() && !QFileInfo::exists(file))
            file = base + "/" + file;
        changeTexts.push_back(text.substr(0, colon == std::string::npos ? text.size() : colon) +
                              ":" + file.toStdString());
    }
    std::vector<WorldChange> changes;
    try {
        changes = parseWorldChanges(changeTexts, "changes");
    } catch (const BadInput& e) {
        fail(path, e.what());
    }
    const long stepBudget =
        wholeNumber(path, "step-budget", o.value("step-budget").toDouble(0), 0, 1000000000);
    if (!changes.empty() || stepBudget > 0) {
        std::string key = "world " + std::to_string(stepBudget);
        for (const std::string& t : changeTexts)
            key += " " + t;
        hash.addData(QByteArray::fromStdString(key));
    }

    for (int m : mazeIndices)
        for (const auto& modeText : modes)
            for (double r : robots)
                for (const auto& plannerText : planners)
                    for (const auto& ruleText : rules)
                        for (double k : ks)
                            for (double a : alphas)
                                for (double b : betas)
                                    for (double g : gammas)
                                        for (double c : costs)
                                            for (double l : losses)
                                                for (double n : noises) {
                                                    ExperimentConfig cfg = preset;
                                                    cfg.params = rulesOf;
                                                    cfg.deadlockEvents = events;
                                                    cfg.freeSpace = freeSpace;
                                                    const auto mode = modeFromName(modeText);
                                                    if (!mode)
                                                        fail(path, "modes: '" + modeText +
                                                                       "' is not dyna, symmetric "
                                                                       "or cooperative");
                                                    if (!findPlanner(plannerText))
                                                        fail(path, "planners: '" + plannerText +
                                                                       "' is not " +
                                                                       plannerNames());
                                                    if (!findDeadlockRule(ruleText))
                                                        fail(path, "deadlock: '" + ruleText +
                                                                       "' is not " +
                                                                       deadlockRuleNames());
                                                    cfg.mode = *mode;
                                                    cfg.robots = wholeNumber(path, "robots", r, 1,
                                                                             kMaxRobots);
                                                    // One robot is what the single-robot modes
                                                    // mean; skip their team sizes.
                                                    if (cfg.mode != ExperimentMode::Cooperative &&
                                                        cfg.robots != 1)
                                                        continue;
                                                    cfg.params.planner = plannerText;
                                                    cfg.deadlock = ruleText;
                                                    cfg.params.planningSteps = wholeNumber(
                                                        path, "planning-steps", k, 0, 1000000);
                                                    cfg.params.alpha = a;
                                                    cfg.params.beta = b;
                                                    cfg.params.gamma =
                                                        g >= 0 ? g
                                                               : autoDiscount(
                                                                     plan.mazes[m].maze.rows(),
                                                                     plan.mazes[m].maze.cols());
                                                    cfg.params.stepCost = c;
                                                    applyPlannerDefaults(cfg.params, givenLearning);
                                                    cfg.loss = l;
                                                    cfg.noise = n;
                                                    cfg.trials = trials;
                                                    cfg.seed = static_cast<std::uint64_t>(seed);
                                                    cfg.maxSteps = maxSteps;
                                                    cfg.changes = changes;
                                                    cfg.stepBudget = stepBudget;
                                                    if (stepBudget > 0 && !o.contains("trials"))
                                                        cfg.trials = 1000000; // the budget ends it
                                                    if (auto problem = validate(cfg))
                                                        fail(path, *problem);
                                                    if (!changes.empty()) {
                                                        try { // a change that cannot ever apply
                                                            const GridExecutor probe(
                                                                plan.mazes[m].maze, cfg, 1);
                                                        } catch (const std::invalid_argument& e) {
                                                            fail(path,
                                                                 plan.mazes[m].label +
                                                                     ": changes: " + e.what());
                                                        }
                                                    }
                                                    if (static_cast<int>(
                                                            robotHomes(plan.mazes[m].maze,
                                                                       cfg.robots)
                                                                .size()) != cfg.robots)
                                                        fail(path, plan.mazes[m].label +
                                                                       ": no room for " +
                                                                       std::to_string(cfg.robots) +
                                                                       " robots");
                                                    for (int run = 1; run <= runs; ++run) {
                                                        SweepJob job{
                                                            static_cast<int>(plan.jobs.size()), m,
                                                            cfg, run, variantLabel};
                                                        plan.jobs.push_back(job);
                                                        hash.addData(QByteArray::fromStdString(
                                                            sweepRowPrefix(plan, job)));
                                                    }
                                                }
}

} // namespace

SweepPlan loadSweepPlan(const QString& path) {
    const TextFile file = readTextFile(path);
    if (!file.error.empty()) throw BadInput(file.error);
    const QByteArray bytes = QByteArray::fromStdString(file.text);
    const JsonObjectParse parse = parseJsonObject(bytes, path.toStdString());
    if (!parse.object) throw BadInput(parse.error);
    const QJsonObject& o = *parse.object;
    for (const QString& key : o.keys())
        if (!knownKeys().contains(key) && key != "variants")
            fail(path, "unknown key '" + key.toStdString() + "'");

    // Variants (docs/sweeps.md): a list of objects, each replacing some keys of the top level, or a
    // list of such lists, crossed. Each object may carry a "label"; a job's variant is the labels
    // of its objects joined by " / ".
    std::vector<std::pair<std::string, QJsonObject>> variants{{"", o}};
    if (o.contains("variants")) {
        const QJsonArray axes = o.value("variants").toArray();
        if (!o.value("variants").isArray() || axes.isEmpty())
            fail(path, "variants: a non-empty list of objects, or of lists of objects");
        const bool crossed = axes[0].isArray();
        std::vector<QJsonArray> lists;
        if (crossed)
            for (int a = 0; a < axes.size(); ++a)
                lists.push_back(axes[a].toArray());
        else
            lists.push_back(axes);
        for (int a = 0; a < static_cast<int>(lists.size()); ++a) {
            if (lists[a].isEmpty()) fail(path, "variants[" + std::to_string(a) + "]: empty list");
            std::vector<std::pair<std::string, QJsonObject>> next;
            for (const auto& [label, merged] : variants)
                for (int v = 0; v < lists[a].size(); ++v) {
                    const std::string where =
                        crossed ? "variants[" + std::to_string(a) + "][" + std::to_string(v) + "]"
                                : "variants[" + std::to_string(v) + "]";
                    if (!lists[a][v].isObject()) fail(path, where + ": not an object");
                    const QJsonObject variant = lists[a][v].toObject();
                    QJsonObject m = merged;
                    for (const QString& key : variant.keys()) {
                        if (key == "label") continue;
                        if (!knownKeys().contains(key))
                            fail(path, where + ": unknown key '" + key.toStdString() + "'");
                        m.insert(key, variant.value(key));
                    }
                    std::string name = variant.value("label").toString().toStdString();
                    if (name.empty()) name = std::to_string(v + 1);
                    next.emplace_back(label.empty() ? name : label + " / " + name, m);
                }
            variants = std::move(next);
        }
    }

    SweepPlan plan;
    const QString base = QFileInfo(path).absolutePath();
    QCryptographicHash hash(QCryptographicHash::Sha256);
    for (const auto& [variantLabel, merged] : variants)
        expandInto(plan, hash, path, base, merged, variantLabel);
    if (plan.jobs.empty()) fail(path, "the sweep has no valid combination");
    plan.fingerprint = hash.result().toHex();
    return plan;
}

std::string sweepCsvHeader() {
    std::string columns; // the planners' parameters that have a column (PlannerRegistry)
    for (const PluginParameter& parameter : plannerParameters())
        if (!parameter.column.empty()) columns += parameter.column + ",";
    return "job,maze,rows,cols,mode,planner,robots,trials,planning_steps,alpha,beta,gamma,step_"
           "cost,loss,noise,deadlock,deadlock_events,policy_limit,revisit_scale,dead_ends,sharing,"
           "mark_free_on_receipt," +
           columns + "free_space,max_steps,variant,seed," + kLegsCsvHeader;
}

std::string sweepRowPrefix(const SweepPlan& plan, const SweepJob& job) {
    const Maze& maze = plan.mazes[job.mazeIndex].maze;
    const ExperimentConfig& c = job.config;
    auto num = [](double v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", v);
        return std::string(buf);
    };
    auto clean = [](std::string label) {
        for (char& ch : label)
            if (ch == ',' || ch == '"' || ch == '\n') ch = ' ';
        return label;
    };
    const std::string label = clean(plan.mazes[job.mazeIndex].label);
    std::string plannerColumns;
    for (const PluginParameter& parameter : plannerParameters())
        if (!parameter.column.empty())
            plannerColumns += optionText(c.params.plannerOptions, parameter) + ",";
    return std::to_string(job.id) + "," + label + "," + std::to_string(maze.rows()) + "," +
           std::to_string(maze.cols()) + "," + modeName(c.mode) + "," + c.params.planner + "," +
           std::to_string(c.robots) + "," + std::to_string(c.trials) + "," +
           std::to_string(c.params.planningSteps) + "," + num(c.params.alpha) + "," +
           num(c.params.beta) + "," + num(c.params.gamma) + "," + num(c.params.stepCost) + "," +
           num(c.loss) + "," + num(c.noise) + "," + c.deadlock + "," +
           deadlockEventsName(c.deadlockEvents) + "," +
           (std::isinf(c.params.policyLimit) ? std::string("none") : num(c.params.policyLimit)) +
           "," + num(c.params.revisitScale) + "," + (c.params.keepDeadEnds ? "keep" : "transform") +
           "," + sharingRuleName(c.params.sharing) + "," +
           (c.params.markFreeOnReceipt ? "on" : "off") + "," + plannerColumns +
           freeSpaceRuleName(c.freeSpace) + "," + std::to_string(c.maxSteps) + "," +
           clean(job.variant) + "," + std::to_string(c.seed) + "," + std::to_string(job.run);
}

} // namespace coopdyna::cli
