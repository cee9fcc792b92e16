#include "cli/LearnerOptions.h"

#include "cli/CliSupport.h"

namespace coopdyna::cli {

QList<QCommandLineOption> learnerOptions() {
    return {
        {"planner",
         "dyna-pi (the paper), dyna-q (Sutton & Barto 8.1) or prioritized (default dyna-pi).",
         "PLANNER", "dyna-pi"},
        {"epsilon", "dyna-q: exploration rate (default 0.1).", "E", "0.1"},
        {"alpha", "Policy step size (default 4; dyna-q 0.1).", "A", "4"},
        {"beta", "Evaluation step size (default 0.1).", "B", "0.1"},
        {"gamma",
         "Discount, or auto: 1 - 1/(rows + cols) of the maze, at least 0.9 (default auto; "
         "dyna-q 0.95).",
         "G", "auto"},
        {"step-cost", "Cost of a step that does not reach the target (default 0.01; dyna-q 0).",
         "C", "0.01"},
        {"policy-limit", "Bound on |w[x][a]| (default 8).", "W", "8"},
        {"revisit-scale",
         "Revisit rule: n-th decision in a cell uses temperature max(1, n/SCALE); 0 is off "
         "(default 4).",
         "SCALE", "4"},
        {"transform-dead-ends", "Apply the paper's transformation inside known dead ends too "
                                "(default: leave them as they are)."},
    };
}

void applyLearnerOptions(const QCommandLineParser& p, DynaParameters& params) {
    const auto planner = plannerFromName(p.value("planner").toStdString());
    if (!planner)
        throw BadInput("--planner: '" + p.value("planner").toStdString() +
                       "' is not dyna-pi, dyna-q or prioritized");
    params.planner = *planner;
    params.epsilon = doubleOption(p, "epsilon");
    params.alpha = doubleOption(p, "alpha");
    params.beta = doubleOption(p, "beta");
    params.autoGamma = p.value("gamma") == "auto";
    if (!params.autoGamma) params.gamma = doubleOption(p, "gamma");
    params.stepCost = doubleOption(p, "step-cost");
    if (*planner == PlannerKind::DynaQ) {
        // The textbook's settings unless given: alpha 0.1, gamma 0.95, reward only at the goal.
        if (!p.isSet("alpha")) params.alpha = 0.1;
        if (!p.isSet("gamma")) {
            params.gamma = 0.95;
            params.autoGamma = false;
        }
        if (!p.isSet("step-cost")) params.stepCost = 0.0;
    }
    params.policyLimit = doubleOption(p, "policy-limit");
    params.revisitScale = doubleOption(p, "revisit-scale");
    params.keepDeadEnds = !p.isSet("transform-dead-ends");
}

} // namespace coopdyna::cli
