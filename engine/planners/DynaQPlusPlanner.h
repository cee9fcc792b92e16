// Sutton & Barto's Dyna-Q+ (section 8.3): Dyna-Q with an exploration bonus for state-actions not
// tried for a long time, for worlds that change.
#pragma once

#include "planners/DynaQPlanner.h"
#include "planners/Planner.h"
#include "planners/PlannerRegistry.h"

namespace coopdyna {

inline constexpr const char* kDynaQPlusPlannerName = "dyna-q-plus";

// Dyna-Q whose hypothetical steps add kappa * sqrt(tau) to the reward, tau the robot's real steps
// since it last tried (x, a) for real. Every action of a planned state is considered: one it has
// never tried leads back to the same state with reward 0 (plus its bonus), the book's footnote.
// The states planned from are those of the model (QModel): the map's known free cells, or those
// it has acted in (the book's). The real choice is Dyna-Q's, epsilon-greedy over Q (no bonus).
class DynaQPlusPlanner final : public Planner {
public:
    DynaQPlusPlanner(double epsilon, double kappa, QModel model)
        : epsilon_(epsilon), kappa_(kappa), model_(model) {}
    std::string_view name() const override;
    std::unique_ptr<Planner> clone() const override;
    void assign(const Planner& other) override;
    void start(DynaAgent& agent) override;
    Action choose(const DynaAgent& agent, Random& rng) const override;
    float learn(DynaAgent& agent, int x, Action a, int y, int target) override;
    void plan(DynaAgent& agent, Random& rng, int steps) override;
    // The tried model and its clock (TriedModel::write), whichever model plans.
    void writeState(std::string& out) const override;
    void readState(StateReader& in, const DynaAgent& agent) override;

    const TriedModel& tried() const { return tried_; }

private:
    double epsilon_;
    double kappa_;
    QModel model_;
    TriedModel tried_;
};

// Its registration (PlannerRegistry.cpp).
PlannerInfo dynaQPlusPlannerInfo();

} // namespace coopdyna
