#include "files/ExperimentConfigJson.h"

#include "planners/PlannerRegistry.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

namespace coopdyna {

namespace {

// One key of the schema: how it is written and how it is read (false: missing or invalid).
struct Field {
    std::string key;
    bool sessionOnly;
    std::function<QJsonValue(const ExperimentConfig&)> write;
    std::function<bool(ExperimentConfig&, const QJsonValue&)> read;
};

Field number(const char* key, bool sessionOnly, double ExperimentConfig::*member) {
    return {key, sessionOnly, [member](const ExperimentConfig& c) { return c.*member; },
            [member](ExperimentConfig& c, const QJsonValue& v) {
                if (!v.isDouble()) return false;
                c.*member = v.toDouble();
                return true;
            }};
}

Field parameter(const char* key, bool sessionOnly, double DynaParameters::*member) {
    return {key, sessionOnly, [member](const ExperimentConfig& c) { return c.params.*member; },
            [member](ExperimentConfig& c, const QJsonValue& v) {
                if (!v.isDouble()) return false;
                c.params.*member = v.toDouble();
                return true;
            }};
}

bool readWhole(const QJsonValue& v, int& out) {
    if (!v.isDouble()) return false;
    const double d = v.toDouble();
    if (d != static_cast<int>(d)) return false;
    out = static_cast<int>(d);
    return true;
}

Field whole(const char* key, bool sessionOnly, int ExperimentConfig::*member) {
    return {key, sessionOnly, [member](const ExperimentConfig& c) { return c.*member; },
            [member](ExperimentConfig& c, const QJsonValue& v) { return readWhole(v, c.*member); }};
}

// A planner's parameter (PlannerRegistry), under its own key (sweep-policy), written as text, or as
// a number for a numeric one. A file written before the key gets the value of the preset its other
// rules belong to: the paper's with the paper's sharing (read before), else the project's.
Field plannerField(const PluginParameter& p) {
    const std::string key = p.key;
    const bool numeric = p.type != PluginParameter::Type::Choice;
    return {key, false,
            [p, numeric](const ExperimentConfig& c) -> QJsonValue {
                const std::string& text = optionText(c.params.plannerOptions, p);
                if (numeric) return optionNumber(c.params.plannerOptions, p);
                return QString::fromStdString(text);
            },
            [p, numeric](ExperimentConfig& c, const QJsonValue& v) {
                if (v.isUndefined()) {
                    c.params.plannerOptions.set(p.key, c.params.sharing == SharingRule::Paper
                                                           ? p.paperValue
                                                           : p.projectValue);
                    return true;
                }
                std::string text;
                if (numeric && v.isDouble())
                    text = numberText(v.toDouble());
                else if (!numeric && v.isString())
                    text = v.toString().toStdString();
                else
                    return false;
                if (parameterError(p, text)) return false;
                c.params.plannerOptions.set(p.key, text);
                return true;
            }};
}

// In the order in which a bad key is named (the first one).
const std::vector<Field>& fields() {
    static const std::vector<Field> table = {
        {"mode", false,
         [](const ExperimentConfig& c) { return QString::fromLatin1(modeName(c.mode)); },
         [](ExperimentConfig& c, const QJsonValue& v) {
             const auto m = modeFromName(v.toString().toStdString());
             if (!v.isString() || !m) return false;
             c.mode = *m;
             return true;
         }},
        {"planner", false,
         [](const ExperimentConfig& c) { return QString::fromStdString(c.params.planner); },
         [](ExperimentConfig& c, const QJsonValue& v) {
             if (!v.isString() || !findPlanner(v.toString().toStdString())) return false;
             c.params.planner = v.toString().toStdString();
             return true;
         }},
        {"deadlock", false,
         [](const ExperimentConfig& c) { return QString::fromStdString(c.deadlock); },
         [](ExperimentConfig& c, const QJsonValue& v) {
             if (!v.isString() || !findDeadlockRule(v.toString().toStdString())) return false;
             c.deadlock = v.toString().toStdString();
             return true;
         }},
        whole("robots", false, &ExperimentConfig::robots),
        whole("trials", false, &ExperimentConfig::trials),
        whole("runs", true, &ExperimentConfig::runs),
        parameter("alpha", false, &DynaParameters::alpha),
        parameter("beta", false, &DynaParameters::beta),
        parameter("gamma", false, &DynaParameters::gamma),
        // `--gamma auto` / the trial panel's auto box: the executor sets gamma from the maze's
        // size (docs/planners.md). Files written before it had their gamma as given: false.
        {"gamma_auto", false, [](const ExperimentConfig& c) { return c.params.autoGamma; },
         [](ExperimentConfig& c, const QJsonValue& v) {
             if (v.isUndefined()) {
                 c.params.autoGamma = false;
                 return true;
             }
             if (!v.isBool()) return false;
             c.params.autoGamma = v.toBool();
             return true;
         }},
        {"planning_steps", false, [](const ExperimentConfig& c) { return c.params.planningSteps; },
         [](ExperimentConfig& c, const QJsonValue& v) {
             return readWhole(v, c.params.planningSteps);
         }},
        parameter("step_cost", false, &DynaParameters::stepCost),
        // No bound (the paper's rules) is "none": JSON has no infinity.
        {"policy_limit", false,
         [](const ExperimentConfig& c) {
             return std::isinf(c.params.policyLimit) ? QJsonValue(QStringLiteral("none"))
                                                     : QJsonValue(c.params.policyLimit);
         },
         [](ExperimentConfig& c, const QJsonValue& v) {
             if (v.toString() == QLatin1String("none")) {
                 c.params.policyLimit = std::numeric_limits<double>::infinity();
                 return true;
             }
             if (!v.isDouble()) return false;
             c.params.policyLimit = v.toDouble();
             return true;
         }},
        parameter("revisit_scale", false, &DynaParameters::revisitScale),
        {"keep_dead_ends", true, [](const ExperimentConfig& c) { return c.params.keepDeadEnds; },
         [](ExperimentConfig& c, const QJsonValue& v) {
             if (!v.isBool()) return false;
             c.params.keepDeadEnds = v.toBool();
             return true;
         }},
        // The next three are written since the rules presets (docs/paper-fidelity.md); a file
        // without them had the project's rules, which are the defaults.
        {"sharing", false,
         [](const ExperimentConfig& c) {
             return QString::fromLatin1(sharingRuleName(c.params.sharing));
         },
         [](ExperimentConfig& c, const QJsonValue& v) {
             if (v.isUndefined()) return true;
             const auto r = sharingRuleFromName(v.toString().toStdString());
             if (!v.isString() || !r) return false;
             c.params.sharing = *r;
             return true;
         }},
        {"mark_free_on_receipt", false,
         [](const ExperimentConfig& c) { return c.params.markFreeOnReceipt; },
         [](ExperimentConfig& c, const QJsonValue& v) {
             if (v.isUndefined()) return true;
             if (!v.isBool()) return false;
             c.params.markFreeOnReceipt = v.toBool();
             return true;
         }},
        {"deadlock_events", false,
         [](const ExperimentConfig& c) {
             return QString::fromLatin1(deadlockEventsName(c.deadlockEvents));
         },
         [](ExperimentConfig& c, const QJsonValue& v) {
             if (v.isUndefined()) return true;
             const auto e = deadlockEventsFromName(v.toString().toStdString());
             if (!v.isString() || !e) return false;
             c.deadlockEvents = *e;
             return true;
         }},
        // The rig's `--planning auto` and its cap (docs/rig.md); files written before them planned
        // K fixed.
        {"planning", false,
         [](const ExperimentConfig& c) {
             return QString::fromLatin1(planningModeName(c.planning));
         },
         [](ExperimentConfig& c, const QJsonValue& v) {
             if (v.isUndefined()) return true;
             const auto m = planningModeFromName(v.toString().toStdString());
             if (!v.isString() || !m) return false;
             c.planning = *m;
             return true;
         }},
        {"planning_cap", false,
         [](const ExperimentConfig& c) { return static_cast<double>(c.planningCap); },
         [](ExperimentConfig& c, const QJsonValue& v) {
             if (v.isUndefined()) return true;
             if (!v.isDouble() || v.toDouble() != std::floor(v.toDouble())) return false;
             c.planningCap = static_cast<long>(v.toDouble());
             return true;
         }},
        // Dyna-PI's free-space assumption (docs/planners.md, "Planning that fills the drive
        // time"); a file without it had no such rule: auto, which changes nothing with fixed K.
        {"free_space", false,
         [](const ExperimentConfig& c) {
             return QString::fromLatin1(freeSpaceRuleName(c.freeSpace));
         },
         [](ExperimentConfig& c, const QJsonValue& v) {
             if (v.isUndefined()) {
                 c.freeSpace = FreeSpaceRule::Auto;
                 return true;
             }
             const auto r = freeSpaceRuleFromName(v.toString().toStdString());
             if (!v.isString() || !r) return false;
             c.freeSpace = *r;
             return true;
         }},
        number("loss", false, &ExperimentConfig::loss),
        number("noise", false, &ExperimentConfig::noise),
        whole("max_steps", false, &ExperimentConfig::maxSteps),
        // A string: JSON numbers lose 64-bit seeds.
        {"seed", false, [](const ExperimentConfig& c) { return QString::number(c.seed); },
         [](ExperimentConfig& c, const QJsonValue& v) {
             bool ok = false;
             const std::uint64_t seed = v.toString().toULongLong(&ok);
             if (!v.isString() || !ok) return false;
             c.seed = seed;
             return true;
         }},
    };
    // One spelling of each key everywhere (issue 26): the command line's, with '-' (the table
    // above lists them as the files before it did, with '_', which are still read).
    static const std::vector<Field> withPlanners = [] {
        std::vector<Field> out = table;
        for (Field& f : out)
            std::replace(f.key.begin(), f.key.end(), '_', '-');
        for (const PluginParameter& p : plannerParameters())
            out.push_back(plannerField(p));
        return out;
    }();
    return withPlanners;
}

bool included(const Field& f, ConfigJsonKeys keys) {
    return keys == ConfigJsonKeys::Session || !f.sessionOnly;
}

// The value under the field's key, or under its spelling before issue 26 ('_' for '-').
QJsonValue valueOf(const QJsonObject& json, const Field& f) {
    const QString key = QString::fromStdString(f.key);
    if (json.contains(key)) return json.value(key);
    return json.value(QString(key).replace('-', '_'));
}

} // namespace

QJsonObject experimentConfigToJson(const ExperimentConfig& config, ConfigJsonKeys keys) {
    QJsonObject json;
    for (const Field& f : fields())
        if (included(f, keys)) json.insert(QString::fromStdString(f.key), f.write(config));
    return json;
}

std::optional<ExperimentConfig> experimentConfigFromJson(const QJsonObject& json,
                                                         ConfigJsonKeys keys, QString& error) {
    ExperimentConfig c;
    for (const Field& f : fields()) {
        if (!included(f, keys)) continue;
        if (!f.read(c, valueOf(json, f))) {
            error = QStringLiteral("'%1' is missing or invalid").arg(QString::fromStdString(f.key));
            return std::nullopt;
        }
    }
    if (const auto problem = validate(c)) {
        error = QString::fromStdString(*problem);
        return std::nullopt;
    }
    return c;
}

ExperimentConfig experimentConfigFromJsonOrDefaults(const QJsonObject& json) {
    ExperimentConfig defaults;
    applyRulesPreset(RulesPreset::Project, defaults); // the front ends' defaults
    ExperimentConfig c = defaults;
    for (const Field& f : fields()) {
        ExperimentConfig attempt = c;
        if (f.read(attempt, valueOf(json, f))) c = attempt;
    }
    if (validate(c)) return defaults;
    return c;
}

} // namespace coopdyna
