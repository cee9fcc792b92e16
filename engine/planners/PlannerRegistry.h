// The planners a run can use, by name: what each is, its parameters, and how to make one.
#pragma once

#include "learning/DynaParameters.h"
#include "plugins/PluginParameter.h"

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace coopdyna {

class Planner;

// A planner's registration: everything the front ends (CLI options and --help, the sweep's keys
// and CSV, the settings JSON, the GUI's panel, checkpoints, the presets) know of it.
struct PlannerInfo {
    std::string name;  // the one spelling: --planner NAME, "planners" in a sweep, the settings
    std::string title; // for people: the GUI's list
    std::string help;  // one line: what it does
    // Its own parameters (keys unique across the planners, or the same declaration).
    std::vector<PluginParameter> parameters;
    // The learning parameters it starts from where a run does not give them, in every front end
    // (keys "alpha", "gamma", "step-cost"; a gamma given here is fixed, not auto).
    std::vector<std::pair<std::string, double>> learningDefaults;
    // Whether it plans with DynaParameters::freeSpace (the free-space rule acts on it).
    bool plansFreeSpace = false;
    bool paperPreset = false; // the planner of the paper preset (`--rules paper`)
    bool projectPreset =
        false; // the planner of the project preset (`--rules project`, the default)
    std::unique_ptr<Planner> (*make)(const DynaParameters& params) = nullptr;
    // What is wrong with `params` for this planner, or nullopt (ExperimentConfig's validate()).
    std::optional<std::string> (*check)(const DynaParameters& params) = nullptr;
};

// Every registered planner, in registration order (the first is the paper's).
const std::vector<PlannerInfo>& registeredPlanners();
const PlannerInfo* findPlanner(std::string_view name);
// "a, b or c": the names, for messages and help.
std::string plannerNames();
// Every planner parameter, each key once, in registration order.
const std::vector<PluginParameter>& plannerParameters();
// The planner's learning defaults applied to `params`, except for the keys in `given`.
void applyPlannerDefaults(DynaParameters& params, const std::vector<std::string>& given);
// The planner parameters of `params` set to their value in the paper (or project) preset.
void applyPlannerPreset(DynaParameters& params, bool paper);
// The name of the planner the paper (or project) preset runs.
const std::string& presetPlanner(bool paper);

} // namespace coopdyna
