// What a planner plug-in is: how one robot picks its real actions, learns from a transition and
// spends its hypothetical steps over its map (docs/planners.md; adding one: docs/architecture.md).
#pragma once

#include "learning/DynaAgent.h"

#include <memory>
#include <string>
#include <string_view>

namespace coopdyna {

class StateReader;

// One robot's planner. The agent owns one and calls it at the points below; the planner reads and
// writes the agent's tables through DynaAgent's public interface (the part for planners) and keeps
// its own state (a queue, counters) as members. Implementations are plain data, copied by clone()
// and assign(), so an agent stays a value.
class Planner {
public:
    virtual ~Planner() = default;
    // The name it is registered under (PlannerRegistry).
    virtual std::string_view name() const = 0;
    virtual std::unique_ptr<Planner> clone() const = 0;
    // Becomes a copy of `other`, a planner of the same kind, reusing its own buffers.
    virtual void assign(const Planner& other) = 0;

    // Once, when the agent is made with fresh tables (e.g. the evaluations' starting value).
    virtual void start(DynaAgent& /*agent*/) {}
    // The robot's real action where it stands. Default: eq. (1) at the decision temperature.
    virtual Action choose(const DynaAgent& agent, Random& rng) const;
    // The update of one transition x -a-> y towards `target` (a cell index, -1 while unknown);
    // returns its TD error. Default: Dyna-PI's (DynaAgent::tdUpdate).
    virtual float learn(DynaAgent& agent, int x, Action a, int y, int target);
    // `steps` hypothetical steps over the agent's map.
    virtual void plan(DynaAgent& agent, Random& rng, int steps) = 0;
    // Nothing is left worth planning: planning that fills the time (planUntil) stops early.
    virtual bool exhausted() const { return false; }

    // What happened to the agent; each default does nothing.
    // A real step of its own policy updated (x, a) with TD error `delta`.
    virtual void learnedRealStep(DynaAgent& /*agent*/, int /*x*/, float /*delta*/, int /*target*/) {
    }
    // The robot found an obstacle at `c` itself (its map did not know it).
    virtual void obstacleSensed(DynaAgent& /*agent*/, Cell /*c*/) {}
    // A team-mate reported `c` blocked.
    virtual void obstacleReceived(DynaAgent& /*agent*/, Cell /*c*/) {}
    // The robot entered the goal, which its map did not know.
    virtual void goalSensed(DynaAgent& /*agent*/) {}
    // A team-mate reported the goal, which the map did not know.
    virtual void goalReceived(DynaAgent& /*agent*/) {}
    // A cell the map held for an obstacle is free (the world changed): the robot entered it, or a
    // team-mate reported that it did. The map already shows it free.
    virtual void obstacleCleared(DynaAgent& /*agent*/, Cell /*c*/) {}
    // The cell the map held for the goal was not the goal (it was moved): the map has no goal now.
    virtual void goalLost(DynaAgent& /*agent*/) {}
    // A received policy value was averaged into w[x][a].
    virtual void policyValueReceived(DynaAgent& /*agent*/, int /*x*/, Action /*a*/) {}
    // The robot turned round at the goal or at home (section 2.2), its policy transformed.
    virtual void turnedRound(DynaAgent& /*agent*/) {}

    // The planner's state in a checkpoint, the tokens of the robot's `sweep` line (the keyword of
    // format 2): a count, then that many entries. Default: " 0", nothing to keep.
    virtual void writeState(std::string& out) const;
    // Reads what writeState() wrote from the current line (StateReader fails with the position).
    // Default: a count of 0.
    virtual void readState(StateReader& in, const DynaAgent& agent);
};

} // namespace coopdyna
