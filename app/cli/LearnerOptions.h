// The learner's and the team's rule options shared by `experiment` and `run`: the rules preset
// (`--rules paper|project`), the planner, the Dyna-PI parameters and every rule where the project
// departs from the paper (docs/paper-fidelity.md).
#pragma once

#include "experiment/ExperimentConfig.h"
#include "grid/Maze.h"

#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QList>
#include <string>

namespace coopdyna::cli {

// --rules, --planner, --epsilon, --alpha, --beta, --gamma, --step-cost, --policy-limit,
// --revisit-scale, --dead-ends (and the older --transform-dead-ends), --sharing,
// --mark-free-on-receipt, --deadlock, --deadlock-events, with both presets in the help text.
QList<QCommandLineOption> learnerOptions();

// Sets `config` to the preset of --rules (project if not given), then every option given on the
// command line on top of it, wherever it stands (`--rules paper --step-cost 0.01` is the paper
// plus a step cost). Planning steps, mode, team and runs are left as they are. Throws BadInput
// naming the option. dyna-q takes the textbook's alpha 0.1, gamma 0.95 and no step cost unless
// they are given (Sutton & Barto, Example 8.1).
void applyLearnerOptions(const QCommandLineParser& parser, ExperimentConfig& config);

// The rules as the engine holds them, one `name value` pair per option, in the options' names:
// "step-cost 0 policy-limit none ..." (printed by `experiment` and `run`); a discount chosen by
// `--gamma auto` reads "gamma 0.984375 (auto)".
std::string describeRules(const ExperimentConfig& config);

// The configuration with `--gamma auto` resolved for the maze (what the executor will use).
ExperimentConfig resolvedRules(ExperimentConfig config, const Maze& maze);

} // namespace coopdyna::cli
