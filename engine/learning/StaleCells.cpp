#include "learning/StaleCells.h"

namespace coopdyna {

std::vector<StaleCell> staleCells(const WorldModel& model, const Maze& maze) {
    std::vector<StaleCell> out;
    const GridShape& shape = model.shape();
    if (!(shape == maze.shape())) return out;
    for (int i = 0; i < shape.cellCount(); ++i) {
        const Cell c = shape.cellAt(i);
        const CellKnowledge k = model.knowledge(i);
        if ((k == CellKnowledge::Obstacle && maze.isFree(c)) ||
            (k == CellKnowledge::Free && maze.isObstacle(c)))
            out.push_back({c, k});
    }
    return out;
}

bool staleGoal(const WorldModel& model, const Maze& maze) {
    return model.goal() && *model.goal() != maze.goal();
}

} // namespace coopdyna
