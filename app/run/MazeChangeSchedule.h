// When the operator's edits of the world during a run take effect (issue 29), for the grid
// executor and the rigs alike: the edit waiting for its point (the next decision, or the team's
// next trial) and a resumed session's recorded changes, applied before the decision they precede.
#pragma once

#include "TrialSetup.h"
#include "experiment/GridExecutor.h"
#include "files/MazeChangeEvent.h"

#include <QString>
#include <functional>
#include <optional>
#include <vector>

namespace coopdyna {

// Where each robot of `team` stands (a finished robot: on the grid it has left the arena; on a rig
// it is parked and holds its cell).
std::vector<RobotCell> robotCellsOf(const GridExecutor& team, bool finishedStay);
// The trial the slowest robot still learning is in (INT_MAX when all have finished).
int slowestTrial(const GridExecutor& team);

class MazeChangeSchedule {
public:
    void clear();
    // The operator's edit; it replaces one still waiting (the maze is the whole world). Between
    // trials: it waits until the slowest robot's trial is past `slowestTrialNow` (nullopt: the
    // one it is in when applyDue first sees the edit, for a caller on another thread).
    void request(const MazeChangeRequest& request, std::optional<int> slowestTrialNow);
    // A resumed session's changes at or after its checkpoint (SessionResume::mazeChanges).
    void setReplay(std::vector<RecordedMazeChange> changes) { replay_ = std::move(changes); }
    bool waiting() const { return pending_.has_value(); }

    struct Outcome {
        std::optional<MazeChange> applied; // the operator's edit took effect
        MazeChangeTiming timing = MazeChangeTiming::NextDecision;
        QString refused;     // ... or was refused (why)
        QString replayError; // a recorded change could not be applied again
    };
    // Before decision `decisions` + 1 of `team` (the world is team.maze()): the recorded changes
    // due, then the operator's edit if its point has come, each through `change` (which replaces
    // the world and throws std::invalid_argument when it cannot).
    Outcome applyDue(const GridExecutor& team, bool finishedStay,
                     const std::function<void(const Maze&)>& change);

private:
    std::optional<MazeChangeRequest> pending_;
    std::optional<int> pendingTrial_;
    std::vector<RecordedMazeChange> replay_;
};

} // namespace coopdyna
