// Sutton & Barto's Dyna-Q (Example 8.1): Q-learning, epsilon-greedy choice, uniform planning.
#pragma once

#include "planners/Planner.h"
#include "planners/PlannerRegistry.h"

#include <cstdint>
#include <vector>

namespace coopdyna {

inline constexpr const char* kDynaQPlannerName = "dyna-q";

// Which model Dyna-Q's planning steps use. Map (project): any state the robot's map knows free,
// any action, the map's prediction (a known obstacle or the edge: stay; an unknown cell: free).
// Tried (Sutton & Barto's tabular model, section 8.2): only state-actions the robot has tried for
// real, each leading where it led last time.
enum class QModel { Map, Tried };

// The tabular model of what the robot's own real steps did (QModel::Tried), and when each
// state-action was last tried (Dyna-Q+'s tau): plain data, kept in checkpoints.
class TriedModel {
public:
    void reset(int cells);
    // A real transition x -a-> y; the clock counts them.
    void record(int x, Action a, int y);
    long clock() const { return clock_; }
    // The cell (x, a) led to last time, -1 if it was never tried.
    int next(int x, Action a) const { return next_[x * kActionCount + coopdyna::index(a)]; }
    // Real transitions since (x, a) was last tried (since the start if never).
    long since(int x, Action a) const {
        const long last = last_[x * kActionCount + coopdyna::index(a)];
        return clock_ - (last < 0 ? 0 : last);
    }
    // The states with a tried action, in the order first tried.
    const std::vector<int>& observed() const { return observed_; }
    // " N clock" and N entries "slot next last" in the order of observed(), slots ascending.
    void write(std::string& out) const;
    void read(StateReader& in, int cells);

private:
    std::vector<int> next_;
    std::vector<long> last_;
    std::vector<int> observed_;
    long clock_ = 0;
};

// Dyna-Q's exploration rate (shared with the planners built on it).
const PluginParameter& dynaQEpsilonParameter();
const PluginParameter& qModelParameter();
// Q(x,a) += alpha (r + bonus + gamma max_b Q(y,b) - Q(x,a)); entering the target gives r = 1 and
// ends it; returns the TD error.
float qUpdate(DynaAgent& agent, int x, Action a, int y, int target, float bonus = 0.0f);
// Epsilon-greedy over Q where the robot stands, ties at random.
Action epsilonGreedy(const DynaAgent& agent, Random& rng, double epsilon);

// The policy table holds Q(x, a); a real action is epsilon-greedy over Q (ties at random); each
// hypothetical step draws a known state and any action and applies one Q-learning update to the
// map's prediction (QModel::Map), or, with the book's model, a state it has acted in and an action
// it took there, and the outcome it saw (QModel::Tried).
class DynaQPlanner final : public Planner {
public:
    DynaQPlanner(double epsilon, QModel model) : epsilon_(epsilon), model_(model) {}
    std::string_view name() const override;
    std::unique_ptr<Planner> clone() const override;
    void assign(const Planner& other) override;
    Action choose(const DynaAgent& agent, Random& rng) const override;
    float learn(DynaAgent& agent, int x, Action a, int y, int target) override;
    void plan(DynaAgent& agent, Random& rng, int steps) override;
    void start(DynaAgent& agent) override;
    void writeState(std::string& out) const override;
    void readState(StateReader& in, const DynaAgent& agent) override;

private:
    double epsilon_;
    QModel model_;
    TriedModel tried_; // kept with QModel::Tried only
};

// Its registration (PlannerRegistry.cpp).
PlannerInfo dynaQPlannerInfo();

} // namespace coopdyna
