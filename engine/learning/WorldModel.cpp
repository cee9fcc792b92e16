#include "learning/WorldModel.h"

#include <vector>

namespace coopdyna {

WorldModel::WorldModel(GridShape shape, Cell home)
    : shape_(shape), home_(home), cells_(shape.cellCount(), CellKnowledge::Unknown) {
    markFree(home);
}

bool WorldModel::markFree(Cell c) {
    if (!shape_.contains(c)) return false;
    const int i = shape_.indexOf(c);
    if (cells_[i] == CellKnowledge::Free) return false;
    if (cells_[i] == CellKnowledge::Obstacle) ++obstacleRevision_; // an obstacle went away
    cells_[i] = CellKnowledge::Free;
    knownFree_.push_back(i);
    ++revision_;
    return true;
}

bool WorldModel::markObstacle(Cell c) {
    if (!shape_.contains(c)) return false;
    const int i = shape_.indexOf(c);
    if (cells_[i] != CellKnowledge::Unknown) return false;
    cells_[i] = CellKnowledge::Obstacle;
    ++revision_;
    ++obstacleRevision_;
    return true;
}

bool WorldModel::markBlocked(Cell c) {
    if (!shape_.contains(c)) return false;
    const int i = shape_.indexOf(c);
    if (cells_[i] != CellKnowledge::Free) return markObstacle(c);
    if (c == home_ || c == goal_) return false;
    cells_[i] = CellKnowledge::Obstacle;
    std::erase(knownFree_, i); // hypothetical steps no longer start there
    ++revision_;
    ++obstacleRevision_;
    return true;
}

bool WorldModel::markGoal(Cell c) {
    if (!shape_.contains(c) || goal_ == c) return false;
    goal_ = c;
    ++revision_;
    ++obstacleRevision_;
    markFree(c);
    return true;
}

bool WorldModel::forgetGoal() {
    if (!goal_) return false;
    goal_.reset();
    ++revision_;
    ++obstacleRevision_;
    return true;
}

} // namespace coopdyna
