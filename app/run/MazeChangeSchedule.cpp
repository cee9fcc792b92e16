#include "MazeChangeSchedule.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace coopdyna {

std::vector<RobotCell> robotCellsOf(const GridExecutor& team, bool finishedStay) {
    std::vector<RobotCell> cells;
    int id = 0;
    for (const RobotRun& r : team.robots()) {
        ++id;
        if (r.finished && !finishedStay) continue;
        cells.push_back(
            RobotCell{id, r.agent.position(), false, r.agent.model().home(), !r.finished});
    }
    return cells;
}

int slowestTrial(const GridExecutor& team) {
    int trial = std::numeric_limits<int>::max();
    for (const RobotRun& r : team.robots())
        if (!r.finished) trial = std::min(trial, r.trial);
    return trial;
}

void MazeChangeSchedule::clear() {
    pending_.reset();
    replay_.clear();
}

void MazeChangeSchedule::request(const MazeChangeRequest& request,
                                 std::optional<int> slowestTrialNow) {
    pending_ = request;
    pendingTrial_ = slowestTrialNow;
}

MazeChangeSchedule::Outcome
MazeChangeSchedule::applyDue(const GridExecutor& team, bool finishedStay,
                             const std::function<void(const Maze&)>& change) {
    Outcome outcome;
    const long decisions = team.ticks();
    while (!replay_.empty() && replay_.front().at <= decisions) {
        const RecordedMazeChange recorded = replay_.front();
        replay_.erase(replay_.begin());
        if (recorded.at < decisions) continue; // in the checkpoint's world already
        try {
            change(changedMaze(team.maze(), recorded.change));
        } catch (const std::exception& e) {
            outcome.replayError = QStringLiteral("the recorded maze change after %1 cannot be "
                                                 "applied again: %2")
                                      .arg(recorded.at)
                                      .arg(QString::fromUtf8(e.what()));
        }
    }
    if (!pending_) return outcome;
    if (!pendingTrial_) pendingTrial_ = slowestTrial(team);
    if (pending_->timing == MazeChangeTiming::BetweenTrials && slowestTrial(team) <= *pendingTrial_)
        return outcome;
    const MazeChangeRequest request = std::move(*pending_);
    pending_.reset();
    const std::optional<MazeChange> diff = mazeChange(team.maze(), request.maze);
    if (diff && diff->empty()) return outcome; // undone before it took effect
    if (QString why = checkRunChange(team.maze(), request.maze, robotCellsOf(team, finishedStay));
        !why.isEmpty()) {
        outcome.refused = std::move(why);
        return outcome;
    }
    try {
        change(request.maze);
    } catch (const std::exception& e) {
        outcome.refused = QString::fromUtf8(e.what());
        return outcome;
    }
    outcome.applied = diff;
    outcome.timing = request.timing;
    return outcome;
}

} // namespace coopdyna
