// The learner's command-line options shared by `experiment` and `run`: planner and Dyna-PI
// parameters.
#pragma once

#include "learning/DynaParameters.h"

#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QList>

namespace coopdyna::cli {

// --planner, --epsilon, --alpha, --beta, --gamma, --step-cost, --policy-limit, --revisit-scale,
// --transform-dead-ends, with the engine's defaults in the help text.
QList<QCommandLineOption> learnerOptions();

// Reads the options of learnerOptions() into `params` (planning steps are left as they are), or
// throws BadInput naming the option. dyna-q takes the textbook's alpha 0.1, gamma 0.95 and no step
// cost unless they are given (Sutton & Barto, Example 8.1).
void applyLearnerOptions(const QCommandLineParser& parser, DynaParameters& params);

} // namespace coopdyna::cli
