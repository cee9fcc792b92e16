// Everything that defines a headless experiment: mode, team, trials, learning and channel settings.
#pragma once

#include "learning/DynaParameters.h"

#include <cstdint>
#include <optional>
#include <string>

namespace coopdyna {

enum class ExperimentMode { Dyna, Symmetric, Cooperative };
enum class DeadlockRule { Yield, Random };

struct ExperimentConfig {
    ExperimentMode mode = ExperimentMode::Cooperative;
    int robots = 2;
    int trials = 5;
    DynaParameters params;
    int runs = 1;
    std::uint64_t seed = 1;
    double loss = 0.0;
    double noise = 0.0;
    DeadlockRule deadlock = DeadlockRule::Yield;
    int maxSteps = 100000; // per leg

    bool symmetric() const { return mode != ExperimentMode::Dyna; }
};

const char* modeName(ExperimentMode mode);
std::optional<ExperimentMode> modeFromName(const std::string& name);
const char* deadlockRuleName(DeadlockRule rule);
std::optional<DeadlockRule> deadlockRuleFromName(const std::string& name);

// A description of what is wrong with the configuration, or nullopt if it is valid.
std::optional<std::string> validate(const ExperimentConfig& config);

// The seed of run `run` (1-based) of an experiment seeded with `seed`.
std::uint64_t runSeed(std::uint64_t seed, int run);

} // namespace coopdyna
