#include "TeamSnapshot.h"

#include "learning/DynaAgent.h"
#include "learning/WorldModel.h"

#include <algorithm>
#include <cmath>

namespace coopdyna {

bool TeamSnapshot::holds(RunCause cause) const {
    return std::any_of(faults.begin(), faults.end(),
                       [cause](const RunCauseNotice& f) { return f.cause == cause; });
}

double headingOf(Action a) {
    switch (a) {
    case Action::Right:
        return 0.0;
    case Action::Down:
        return M_PI / 2; // +y is down the rows
    case Action::Left:
        return M_PI;
    case Action::Up:
        return -M_PI / 2;
    }
    return 0.0;
}

StaleKnowledge staleKnowledge(const RobotSnapshot& robot, const Maze& world) {
    StaleKnowledge stale;
    const int cells = world.shape().cellCount();
    if (static_cast<int>(robot.knowledge.size()) != cells) return stale;
    for (int i = 0; i < cells; ++i) {
        const auto k = static_cast<CellKnowledge>(robot.knowledge[static_cast<std::size_t>(i)]);
        const Cell c = world.shape().cellAt(i);
        if (k == CellKnowledge::Obstacle && world.isFree(c)) stale.believedBlocked.push_back(c);
        if (k == CellKnowledge::Free && world.isObstacle(c)) stale.believedFree.push_back(c);
    }
    return stale;
}

void copyAgentTables(RobotSnapshot& r, const DynaAgent& agent) {
    r.position = agent.position();
    r.home = agent.home();
    r.leg = agent.leg();
    r.target = agent.target();
    const int cells = static_cast<int>(agent.model().shape().cellCount());
    r.arrows.resize(static_cast<std::size_t>(cells));
    r.knowledge.resize(static_cast<std::size_t>(cells));
    for (int i = 0; i < cells; ++i) {
        const std::optional<Action> a = agent.policy().arrow(i);
        r.arrows[static_cast<std::size_t>(i)] = a ? static_cast<std::int8_t>(index(*a)) : kNoArrow;
        r.knowledge[static_cast<std::size_t>(i)] =
            static_cast<std::uint8_t>(agent.model().knowledge(i));
    }
    r.knownGoal = agent.model().goal();
    r.evaluation[0] = agent.evaluation(Leg::Forward);
    r.evaluation[1] = agent.evaluation(Leg::Back);
}

} // namespace coopdyna
