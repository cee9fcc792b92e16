// One robot's learner: Dyna-PI (Sutton 1990; paper, section 2.1) with the symmetric extension
// (section 2.2) and the receiving side of cooperation (section 2.3).
#pragma once

#include "grid/GridTypes.h"
#include "learning/DynaParameters.h"
#include "learning/PolicyTable.h"
#include "learning/SymmetricTransform.h"
#include "learning/WorldModel.h"
#include "random/Random.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <map>
#include <memory>
#include <optional>
#include <vector>

namespace coopdyna {

// What happened to a real decision in the world.
enum class StepOutcome {
    Moved,             // the robot entered the cell ahead
    BlockedByObstacle, // it sensed an obstacle (or the arena's edge) ahead and stayed
    Stayed,            // it stayed for another reason (another robot ahead, or it waited)
};

// A policy value another robot can use: always goal-directed (docs/learning-rules.md).
struct SharedPolicyValue {
    PolicyEntry entry;
    float value;
};

struct RealStepReport {
    Leg leg;               // the leg the step belonged to
    bool legEnded = false; // the step entered the leg's target
    std::optional<Cell> discoveredObstacle;
    std::optional<Cell> discoveredGoal;
    // The world changed under the robot's map (GridExecutor::changeMaze): it entered a cell its
    // map held for an obstacle, or the cell it held for the goal was not the goal.
    std::optional<Cell> discoveredFree;
    std::optional<Cell> goalGone;
    std::optional<SharedPolicyValue> shared; // set when the step updated the policy
};

class Planner; // planners/Planner.h

// Holds an agent's planner as a value: a copy clones it (or assigns into one of the same kind,
// reusing its buffers), so agents copy and move as plain data.
class PlannerSlot {
public:
    PlannerSlot() = default;
    explicit PlannerSlot(std::unique_ptr<Planner> planner);
    PlannerSlot(const PlannerSlot& other);
    PlannerSlot& operator=(const PlannerSlot& other);
    PlannerSlot(PlannerSlot&& other) noexcept;
    PlannerSlot& operator=(PlannerSlot&& other) noexcept;
    ~PlannerSlot();
    Planner* operator->() const { return planner_.get(); }
    Planner& operator*() const { return *planner_; }

private:
    std::unique_ptr<Planner> planner_;
};

class DynaAgent {
public:
    // `symmetric`: after the goal the robot learns its way home with the transformed policy
    // (section 2.2); otherwise it is put back home after each trip (classic Dyna; simulation only).
    // Dense neighbour indices of a grid (-1 outside): one table can serve every robot of a team.
    using NeighbourTable = std::vector<std::array<int, kActionCount>>;
    static std::shared_ptr<const NeighbourTable> neighbourTable(GridShape shape);

    // `neighbours`: a table from neighbourTable(shape) to share (built here if null). The planner
    // is the registered one named by params.planner (PlannerRegistry; std::invalid_argument for
    // a name that is none).
    DynaAgent(GridShape shape, Cell home, DynaParameters params, bool symmetric,
              std::shared_ptr<const NeighbourTable> neighbours = nullptr);

    const DynaParameters& parameters() const { return params_; }
    bool symmetric() const { return symmetric_; }
    Cell position() const { return position_; }
    Cell home() const { return model_.home(); }
    Leg leg() const { return leg_; }
    // The cell this leg must reach: the goal (once known) on a forward leg, home on a back leg.
    std::optional<Cell> target() const;

    const PolicyTable& policy() const { return policy_; }
    const WorldModel& model() const { return model_; }
    const std::vector<float>& evaluation(Leg leg) const { return values_[static_cast<int>(leg)]; }

    // The planner's choice of the real action where the robot stands: Dyna-PI's is a draw from
    // eq. (1) at the current position (at a raised temperature where the robot keeps coming back
    // to this cell in the current leg: the revisit rule).
    Action chooseAction(Random& rng) const;
    float decisionTemperature() const;
    // Real decisions taken at `c` so far in the current leg.
    int decisionsHere(Cell c) const;

    // Applies the outcome of a real decision, then runs the K hypothetical steps. `learn` is false
    // for a move the robot did not choose from its policy (deadlock rules): it then updates neither
    // its policy nor its evaluation for that transition (section 2.4), but its map still learns.
    // `enteredGoal` tells the robot that the cell it moved into is the goal (it recognises the goal
    // by entering it).
    RealStepReport realStep(Action action, StepOutcome outcome, bool enteredGoal, bool learn,
                            Random& rng) {
        return realStep(action, outcome, enteredGoal, learn, rng, params_.planningSteps);
    }
    // The same with `planningSteps` hypothetical steps instead of K (0 for a caller that plans
    // itself between decisions: the rig's `--planning auto`).
    RealStepReport realStep(Action action, StepOutcome outcome, bool enteredGoal, bool learn,
                            Random& rng, int planningSteps);

    // `steps` hypothetical steps over the model (the planner's inner loop).
    void plan(Random& rng, int steps);
    // Planning that fills the time until a decision is due (the rig's `--planning auto`): at least
    // `minSteps` hypothetical steps whatever `stop` says, then more until `stop` is set or
    // `maxSteps` are done; returns how many it did. `stop` is read every kStopCheckSteps steps, so
    // the call returns within that many steps of the flag. The steps are plan()'s (with `stop`
    // set before the call, planUntil(rng, stop, K, K) is plan(rng, K)); it also returns when the
    // planner has nothing left worth planning (Planner::exhausted()). No allocation.
    static constexpr long kStopCheckSteps = 64;
    long planUntil(Random& rng, const std::atomic<bool>& stop, long minSteps, long maxSteps);
    // Hypothetical steps done so far (plan() and planUntil() together).
    long plannedSteps() const { return plannedSteps_; }

    // Cooperation, receiving side (section 2.3).
    // A team-mate found `c` blocked (a robot parked there on the rig, or a wall): an obstacle even
    // if it was known free, unless this robot stands there.
    void receiveObstacle(Cell c);
    void receiveGoal(Cell c);
    // A team-mate entered `c`, which its map held for an obstacle: free now (the world changed).
    void receiveFree(Cell c);
    // A team-mate entered `c`, held for the goal, and it was not the goal: the goal is unknown
    // again unless this robot's map already has it elsewhere.
    void receiveGoalGone(Cell c);
    // w = (w + value) / 2 for a goal-directed value: at once on a forward leg, on a back leg right
    // after the robot turns round at home.
    void receivePolicyValue(const SharedPolicyValue& value);
    // How many received values wait for the turn at home.
    std::size_t pendingPolicyValues() const;

    // An agent is plain data (the neighbour table is shared and immutable), copied and moved as a
    // whole. Copy-assigning one agent of a grid to another of the same grid reuses the target's
    // buffers (no allocation once they have grown to the map), and std::swap exchanges two agents
    // without copying: the rig's planning shadows (docs/planners.md, "The shadow").

    // For restoring a checkpoint and for tests: the learner's whole state is plain data.
    PolicyTable& mutablePolicy() { return policy_; }
    std::vector<float>& mutableEvaluation(Leg leg) { return values_[static_cast<int>(leg)]; }
    WorldModel& mutableModel() {
        deadEndsRevision_ = ~0ull; // the caller may replace the whole map
        openCellsRevision_ = ~0ull;
        return model_;
    }
    void setPosition(Cell c) { position_ = c; }
    void setLeg(Leg leg) { leg_ = leg; }
    // Values received on a back leg, folded per entry: k averagings w = (w + v_i) / 2 in a row are
    // w / 2^k + offset, so memory stays bounded by the table however long the leg.
    struct PendingAverage {
        int count = 0;
        double offset = 0;
        bool operator==(const PendingAverage&) const = default;
    };
    using PendingAverages = std::map<int, PendingAverage>; // key: cell index * 4 + action
    const PendingAverages& pendingValues() const { return pending_; }
    void setPendingValues(PendingAverages values) { pending_ = std::move(values); }
    // (cell index, decisions) for the cells decided in during the current leg.
    std::vector<std::pair<int, int>> decisionCounts() const;
    void setDecisionCounts(const std::vector<std::pair<int, int>>& counts);
    // The planner, with its own state (e.g. the prioritized planner's queue, which a checkpoint
    // keeps: Planner::writeState). Restoring a state goes through the planner (readState).
    const Planner& planner() const { return *planner_; }
    Planner& mutablePlanner() { return *planner_; }

    // For planners (engine/planners): the tables, the map's predictions and the TD rule.
    GridShape shape() const { return shape_; }
    const NeighbourTable& neighbours() const { return *neighbours_; }
    // The cell index of target(), -1 while it is unknown.
    int targetIndex() const;
    // The evaluation of the current leg.
    std::vector<float>& currentEvaluation() { return values_[static_cast<int>(leg_)]; }
    const std::vector<float>& currentEvaluation() const { return values_[static_cast<int>(leg_)]; }
    // The map's prediction for (x, a): blocked by a known obstacle or the edge means staying.
    int predict(int x, Action a) const {
        const int y = (*neighbours_)[x][coopdyna::index(a)];
        return (y < 0 || model_.knownObstacle(y)) ? x : y;
    }
    // One TD update for the transition (x, a) -> y: delta = r + gamma V(y) - V(x); V(x) += beta
    // delta; w[x][a] += alpha delta. Entering the target gives r = 1 and its value counts as 0;
    // every other step costs the step cost. Returns delta.
    float tdUpdate(int x, Action a, int y, int target) {
        const bool reached = y == target;
        const float reward = reached ? 1.0f : -static_cast<float>(params_.stepCost);
        const float alpha = static_cast<float>(params_.alpha);
        const float limit = static_cast<float>(params_.policyLimit);
        std::vector<float>& v = values_[static_cast<int>(leg_)];
        const float next = reached ? 0.0f : v[y];
        const float delta = reward + static_cast<float>(params_.gamma) * next - v[x];
        v[x] += static_cast<float>(params_.beta) * delta;
        policy_.set(x, a, std::clamp(policy_.value(x, a) + alpha * delta, -limit, limit));
        return delta;
    }
    // The TD error an update of (x, a) would have now.
    float tdError(int x, Action a, int target) const {
        const std::vector<float>& v = values_[static_cast<int>(leg_)];
        const int y = predict(x, a);
        const bool reached = y == target;
        const float reward = reached ? 1.0f : -static_cast<float>(params_.stepCost);
        return reward + static_cast<float>(params_.gamma) * (reached ? 0.0f : v[y]) - v[x];
    }
    // The states uniform planning starts from: the known free cells, and with the free-space
    // assumption (DynaParameters::freeSpace) once the target is known every cell not known to be
    // an obstacle.
    const std::vector<int>& planningStates(int target);

private:
    int index(Cell c) const { return shape_.indexOf(c); }
    void turnRound();
    void average(const SharedPolicyValue& value);
    const std::vector<char>& deadEnds();

    GridShape shape_;
    DynaParameters params_;
    bool symmetric_;
    std::shared_ptr<const NeighbourTable> neighbours_;
    WorldModel model_;
    PolicyTable policy_;
    std::array<std::vector<float>, 2> values_; // V for the forward and the back leg
    Cell position_;
    Leg leg_ = Leg::Forward;
    PendingAverages pending_;
    PlannerSlot planner_;
    std::vector<char>
        deadEnds_; // knownDeadEnds() of the map at obstacleRevision() deadEndsRevision_
    std::uint64_t deadEndsRevision_ = ~0ull;
    std::vector<int> openCells_; // planningStates() under the free-space assumption, at:
    std::uint64_t openCellsRevision_ = ~0ull;
    std::vector<std::uint32_t> decisionLeg_;   // which leg the count below belongs to
    std::vector<std::uint16_t> decisionCount_; // real decisions per cell in that leg
    std::uint32_t legSerial_ = 1;
    long plannedSteps_ = 0;
};

} // namespace coopdyna
