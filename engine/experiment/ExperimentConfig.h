// Everything that defines a headless experiment: mode, team, trials, learning and channel settings.
#pragma once

#include "grid/Maze.h"
#include "learning/DynaParameters.h"
#include "team/DeadlockRuleRegistry.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace coopdyna {

enum class ExperimentMode { Dyna, Symmetric, Cooperative };
// How many hypothetical steps a robot makes per real decision. Fixed: exactly K after every real
// step (the paper; reproducible). Auto (the rig only): each robot plans on the rig's planning
// thread between its decisions until the next one is due: at least K, at most planningCap per
// decision (docs/planners.md, "Planning that fills the drive time").
enum class PlanningMode { Fixed, Auto };
// Whether dyna-pi's planning makes the free-space assumption (DynaParameters::freeSpace). Auto
// (project): with `--planning auto` only, where planning to convergence on the map as known would
// otherwise lock the robots onto the first route they found (docs/planners.md); fixed K keeps the
// paper's rule and its results. On, Off: always, never (Off: the paper).
enum class FreeSpaceRule { Auto, On, Off };
// The two presets of every rule where the project departs from the paper (docs/paper-fidelity.md).
enum class RulesPreset { Project, Paper };

// A scripted change of the world (`experiment --change STEP:FILE.maze`): once the team has made
// `step` real steps, `maze` replaces the world at the next decision at which it can (no robot
// stands on a cell it makes an obstacle: GridExecutor::changeProblem). The robots are not told.
struct WorldChange {
    long step = 0;
    Maze maze;
    std::string source; // where it came from (a file name), for messages
};

struct ExperimentConfig {
    ExperimentMode mode = ExperimentMode::Cooperative;
    int robots = 2;
    int trials = 5;
    DynaParameters params;
    int runs = 1;
    std::uint64_t seed = 1;
    double loss = 0.0;
    double noise = 0.0;
    // The deadlock rule: the name of a registered one (team/DeadlockRuleRegistry.h).
    std::string deadlock = presetDeadlockRule(false);
    // Which clashes call it (DeadlockRuleRegistry.h).
    DeadlockEvents deadlockEvents = DeadlockEvents::Extended;
    int maxSteps = 100000; // per leg
    PlanningMode planning = PlanningMode::Fixed;
    long planningCap = 100000; // auto: most hypothetical steps per robot between two decisions
    FreeSpaceRule freeSpace = FreeSpaceRule::Auto;
    // Scripted changes of the world, in order of step (validate() checks the order).
    std::vector<WorldChange> changes;
    // The run ends once the team has made this many real steps (0: no budget; the book's
    // experiments, episodic with a fixed number of steps). The tick that reaches it is completed.
    long stepBudget = 0;

    bool symmetric() const { return mode != ExperimentMode::Dyna; }
};

const char* modeName(ExperimentMode mode);
std::optional<ExperimentMode> modeFromName(const std::string& name);

const char* deadlockEventsName(DeadlockEvents events);
std::optional<DeadlockEvents> deadlockEventsFromName(const std::string& name);
const char* planningModeName(PlanningMode mode);
std::optional<PlanningMode> planningModeFromName(const std::string& name);
const char* freeSpaceRuleName(FreeSpaceRule rule);
std::optional<FreeSpaceRule> freeSpaceRuleFromName(const std::string& name);
// DynaParameters::freeSpace as the rule gives it for the config's planning mode.
bool freeSpaceFor(const ExperimentConfig& config);
const char* rulesPresetName(RulesPreset rules);
std::optional<RulesPreset> rulesPresetFromName(const std::string& name);

// Sets every rule of the preset in `config` (the rest is left as it is). Project: step cost 0.01,
// |w| <= 8, revisit scale 4, dead ends kept, oriented sharing, received values mark their cells
// free, extended deadlock events, the yield rule, and the planner registered as the project's
// (prioritized sweeping). Paper: step cost 0, no bound on w, no revisit rule, the transformation
// everywhere, the paper's sharing, no marking, the paper's deadlock events, its random-action rule
// and its planner (Dyna-PI). Both pin the paper's alpha 4, beta 0.1 and K = 100; the discount is
// the paper's 0.9 in the paper preset and chosen from the maze's size (autoGamma, `--gamma auto`)
// in the project's. Both keep K fixed (PlanningMode::Fixed): auto planning is a departure a run
// asks for (`--planning auto`).
void applyRulesPreset(RulesPreset rules, ExperimentConfig& config);

// A description of what is wrong with the configuration, or nullopt if it is valid.
std::optional<std::string> validate(const ExperimentConfig& config);

// The seed of run `run` (1-based) of an experiment seeded with `seed`.
std::uint64_t runSeed(std::uint64_t seed, int run);

} // namespace coopdyna
