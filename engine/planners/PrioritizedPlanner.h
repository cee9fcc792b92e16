// Dyna-PI with prioritized sweeping (Moore & Atkeson 1993; Peng & Williams 1993): the K planning
// steps back up the states whose evaluation is most out of date (docs/planners.md).
#pragma once

#include "learning/PriorityQueue.h"
#include "planners/Planner.h"
#include "planners/PlannerRegistry.h"

namespace coopdyna {

class PrioritizedPlanner final : public Planner {
public:
    // How a full backup moves the policy row (docs/planners.md, "Exploring before the goal is
    // known"). Values (project): the row is set from the action values, w_a = max(0, limit +
    // (alpha / c) (q_a - max_b q_b)) (eq. (1) over the action values measured in step costs), and
    // an obstacle the robot bumps into seeds the sweep at its neighbours, as a received one does.
    // Td (paper): Dyna-PI's policy step for every action, w_a += (alpha / c) (q_a - V(x)), clamped
    // to the limit; a bumped obstacle queues only the robot's cell.
    enum class Policy { Values, Td };
    // Which queued states are backed up first while the leg's target is unknown (docs/planners.md,
    // "Where the budget goes while exploring"). None (both presets): the highest priority anywhere.
    // Robot: a priority is divided by 1 + d / 4, d the Manhattan distance from the queued state
    // to the robot when it is queued.
    enum class Focus { None, Robot };

    PrioritizedPlanner(Policy policy, Focus focus, double threshold)
        : policy_(policy), focus_(focus), threshold_(static_cast<float>(threshold)) {}

    std::string_view name() const override;
    std::unique_ptr<Planner> clone() const override;
    void assign(const Planner& other) override;
    void start(DynaAgent& agent) override;
    void plan(DynaAgent& agent, Random& rng, int steps) override;
    bool exhausted() const override { return sweep_.empty(); }
    void learnedRealStep(DynaAgent& agent, int x, float delta, int target) override;
    void obstacleSensed(DynaAgent& agent, Cell c) override;
    void obstacleReceived(DynaAgent& agent, Cell c) override { seedAround(agent, c); }
    void goalSensed(DynaAgent& agent) override;
    void goalReceived(DynaAgent& agent) override;
    void obstacleCleared(DynaAgent& agent, Cell c) override;
    void goalLost(DynaAgent& agent) override { seedEverywhere(agent); }
    void policyValueReceived(DynaAgent& agent, int x, Action a) override;
    void turnedRound(DynaAgent& agent) override { seedEverywhere(agent); }
    void writeState(std::string& out) const override;
    void readState(StateReader& in, const DynaAgent& agent) override;

    // The queue: (cell index, priority) in cell order. Restoring it (states in range, each once,
    // finite priorities >= 0; else false and nothing changes) continues the sweeps exactly.
    std::vector<std::pair<int, float>> queueEntries() const;
    bool setQueueEntries(const std::vector<std::pair<int, float>>& entries);

private:
    float sweepState(DynaAgent& agent, int x, int target); // a full backup; the change of V(x)
    void queuePredecessors(DynaAgent& agent, int x, float change, int target);
    float focus(const DynaAgent& agent, int x, int target) const;
    void seedAround(DynaAgent& agent, Cell c);
    void seedEverywhere(DynaAgent& agent);

    Policy policy_;
    Focus focus_;
    float threshold_; // the smallest |TD error| worth queueing
    SweepQueue sweep_;
};

// Its registration (PlannerRegistry.cpp).
PlannerInfo prioritizedPlannerInfo();

} // namespace coopdyna
