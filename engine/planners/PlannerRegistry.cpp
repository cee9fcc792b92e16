#include "planners/PlannerRegistry.h"

#include "names/NameTable.h"
#include "planners/DynaPiPlanner.h"
#include "planners/DynaQPlanner.h"
#include "planners/DynaQPlusPlanner.h"
#include "planners/PrioritizedPlanner.h"

#include <algorithm>
#include <stdexcept>

namespace coopdyna {

const std::vector<PlannerInfo>& registeredPlanners() {
    // The registrations: one line per planner (docs/architecture.md, "Adding a planner").
    static const std::vector<PlannerInfo> planners{
        dynaPiPlannerInfo(),
        dynaQPlannerInfo(),
        prioritizedPlannerInfo(),
        dynaQPlusPlannerInfo(),
    };
    return planners;
}

const PlannerInfo* findPlanner(std::string_view name) {
    for (const PlannerInfo& p : registeredPlanners())
        if (p.name == name) return &p;
    return nullptr;
}

std::string plannerNames() {
    std::vector<std::string> names;
    for (const PlannerInfo& p : registeredPlanners())
        names.push_back(p.name);
    return joinNames(names);
}

const std::vector<PluginParameter>& plannerParameters() {
    static const std::vector<PluginParameter> parameters = [] {
        std::vector<PluginParameter> out;
        for (const PlannerInfo& p : registeredPlanners())
            for (const PluginParameter& q : p.parameters)
                if (!findParameter(out, q.key)) out.push_back(q);
        return out;
    }();
    return parameters;
}

void applyPlannerDefaults(DynaParameters& params, const std::vector<std::string>& given) {
    const PlannerInfo* info = findPlanner(params.planner);
    if (!info) return;
    for (const auto& [key, value] : info->learningDefaults) {
        if (std::find(given.begin(), given.end(), key) != given.end()) continue;
        if (key == "alpha")
            params.alpha = value;
        else if (key == "gamma") {
            params.gamma = value;
            params.autoGamma = false;
        } else if (key == "step-cost")
            params.stepCost = value;
        else
            throw std::logic_error("planner " + info->name + ": no learning parameter " + key);
    }
}

const std::string& presetPlanner(bool paper) {
    for (const PlannerInfo& p : registeredPlanners())
        if (paper ? p.paperPreset : p.projectPreset) return p.name;
    throw std::logic_error(std::string("no planner is registered for the ") +
                           (paper ? "paper" : "project") + " preset");
}

void applyPlannerPreset(DynaParameters& params, bool paper) {
    for (const PluginParameter& p : plannerParameters())
        params.plannerOptions.set(p.key, paper ? p.paperValue : p.projectValue);
}

} // namespace coopdyna
