// Turns the robots' chosen moves for one synchronous step into moves that never put two robots in
// one cell nor swap two robots (paper, section 2.4); shared by the grid executor and the rig.
#pragma once

#include "grid/GridTypes.h"
#include "grid/Maze.h"
#include "learning/DynaAgent.h"
#include "learning/PolicyTable.h"
#include "learning/WorldModel.h"
#include "random/Random.h"

#include <memory>
#include <optional>
#include <vector>

namespace coopdyna {

enum class DeadlockRule; // experiment/ExperimentConfig.h

// What one robot brings to a step: where it is, what it chose, and what it knows. Pointers are
// non-owning, must be set for a present robot, and are only read during resolve().
struct RobotSituation {
    bool present = true; // false: the robot has left the arena (it blocks no one)
    Cell position;
    Action choice = Action::Left;      // its draw from eq. (1) for this step
    const WorldModel* model = nullptr; // its own map
    const PolicyTable* policy = nullptr;
    std::optional<Cell> target; // its leg's target, if it knows it
    long sinceTarget = 0;       // real steps since it last reached a target: its priority
    Random* rng = nullptr;      // its own random stream (the random rule draws from it)
};

// The move a robot makes in the step.
struct TeamMove {
    std::optional<Action> action;              // the action attempted; nullopt: the robot waits
    StepOutcome outcome = StepOutcome::Stayed; // what the attempt does in the world
    bool forced = false;   // not the robot's own choice: it learns nothing from it (section 2.4)
    bool deadlock = false; // the robot was part of a deadlock in this step (counted per leg)
};

// The robot's situation as a snapshot of its learner (for callers that hold DynaAgents).
RobotSituation situationOf(const DynaAgent& agent, Action choice, long sinceTarget, Random& rng);

// Section 2.4's deadlocks among the chosen moves: two or more robots stepping into one cell, two
// robots face to face planning to swap, a step into a cell whose robot stays, and closed chains of
// robots each stepping into the next one's cell. `arena` answers what the robots sense ahead.
// Returns one flag per robot.
std::vector<bool> findDeadlocks(const std::vector<RobotSituation>& robots, const Maze& arena);

// A rule that decides every robot's move for one step. Implementations may keep state between
// steps (priorities, a plan being played), so use one resolver per team and call it every step.
class DeadlockResolver {
public:
    virtual ~DeadlockResolver() = default;
    // One move per robot (absent robots get a wait). The result never puts two present robots in
    // one cell and never swaps two of them, given that every move that is not Moved stays.
    virtual std::vector<TeamMove> resolve(const std::vector<RobotSituation>& robots,
                                          const Maze& arena) = 0;
};

// The paper's rule (section 2.4): each robot in a deadlock draws an action uniformly from those
// its map allows and takes it if it is executable, learning nothing from it.
class RandomDeadlockRule final : public DeadlockResolver {
public:
    std::vector<TeamMove> resolve(const std::vector<RobotSituation>& robots,
                                  const Maze& arena) override;
};

std::unique_ptr<DeadlockResolver> makeDeadlockResolver(DeadlockRule rule);

// The moves every robot would make with no rule at all: its own choice, sensed.
std::vector<TeamMove> chosenMoves(const std::vector<RobotSituation>& robots, const Maze& arena);

} // namespace coopdyna
