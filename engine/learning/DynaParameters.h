// The learning parameters of one robot's Dyna-PI agent (paper, section 4, and the README).
#pragma once

namespace coopdyna {

struct DynaParameters {
    double alpha = 4.0;       // policy step size: w[x][a] += alpha * delta
    double beta = 0.1;        // evaluation step size: V(x) += beta * delta
    double gamma = 0.9;       // discount
    int planningSteps = 100;  // K hypothetical steps after every real step
    double stepCost = 0.01;   // reward -stepCost for every step that does not reach the target
    double policyLimit = 8.0; // |w[x][a]| <= policyLimit (docs/learning-rules.md, "traps")
    // Real decisions in a cell already decided in n times this leg use eq. (1) at temperature
    // max(1, n / revisitScale); 0 turns the rule off (docs/learning-rules.md, "traps").
    double revisitScale = 4.0;
};

// The two directions of the symmetric algorithm (section 2.2): each has its own evaluation.
enum class Leg { Forward = 0, Back = 1 };

constexpr const char* legName(Leg leg) { return leg == Leg::Forward ? "forward" : "back"; }

} // namespace coopdyna
