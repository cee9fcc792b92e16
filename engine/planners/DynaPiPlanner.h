// The paper's planner (section 2.1): eq. (1)'s draws, Dyna-PI's TD rule, uniform planning.
#pragma once

#include "planners/DynaQPlanner.h"
#include "planners/Planner.h"
#include "planners/PlannerRegistry.h"

namespace coopdyna {

// Dyna-PI (Sutton 1990): the real action is a draw from eq. (1); each hypothetical step draws a
// state the map knows and an action from eq. (1) there, and applies the TD rule to the map's
// prediction. With the free-space assumption (DynaParameters::freeSpace) the unseen cells are
// planned from as well once the target is known.
//
// With an exploration bonus kappa > 0 (`--pi-bonus KAPPA`; 0, off, by default) it is Dyna-Q+'s
// idea in Dyna-PI's rule (docs/planners.md, "Worlds that change"): the reward of a hypothetical
// step of (x, a) gets kappa * sqrt(tau), tau the robot's real steps since it last tried (x, a);
// the action is drawn uniformly, so that every action of a state is backed up with its bonus as
// in Dyna-Q+ (eq. (1) would almost never draw the actions a saturated row has given up), and V(x)
// takes the TD step of eq. (1)'s expectation over the four actions.
class DynaPiPlanner final : public Planner {
public:
    explicit DynaPiPlanner(double bonus = 0) : bonus_(bonus) {}
    std::string_view name() const override;
    std::unique_ptr<Planner> clone() const override;
    void assign(const Planner& other) override;
    void start(DynaAgent& agent) override;
    float learn(DynaAgent& agent, int x, Action a, int y, int target) override;
    void plan(DynaAgent& agent, Random& rng, int steps) override;
    // With a bonus: when each state-action was last tried (TriedModel::write); else " 0".
    void writeState(std::string& out) const override;
    void readState(StateReader& in, const DynaAgent& agent) override;

private:
    void planWithBonus(DynaAgent& agent, Random& rng, int steps);

    double bonus_;
    TriedModel tried_; // kept with a bonus only
};

// Its registration (PlannerRegistry.cpp).
PlannerInfo dynaPiPlannerInfo();

} // namespace coopdyna
