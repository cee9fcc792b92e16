// A change of the world during a run as events.log records it: `maze-changed tick=40
// blocked=2,3;2,4 freed=_ goal=_ | ...` (the grid counts ticks, the rigs decisions), read back
// when a session is resumed so the change is applied again at the same point.
#pragma once

#include "files/SessionEventLog.h"
#include "grid/MazeChange.h"

#include <QString>
#include <optional>

namespace coopdyna {

// When an operator's edit takes effect: before the team's next decision, or once the team has
// begun its next trial (the trial the slowest robot is in moves on).
enum class MazeChangeTiming { NextDecision, BetweenTrials };
const char* mazeChangeTimingKey(MazeChangeTiming timing); // "next-decision", "between-trials"
std::optional<MazeChangeTiming> mazeChangeTimingFromKey(const QString& key);

// The change, applied before decision `at` + 1 (`atKey`: "tick" on the grid, "decision" on a rig).
SessionEvent mazeChangedEvent(const MazeChange& change, MazeChangeTiming timing,
                              const QString& atKey, long at);
// For the operator: "(2, 3) and (2, 4) blocked, (1, 1) freed, the goal moved to (0, 8)".
QString mazeChangeText(const MazeChange& change);

struct RecordedMazeChange {
    MazeChange change;
    long at = 0; // the tick or decision after which it applies
};
// The change a maze-changed event records; nullopt, with `error` naming the field, otherwise.
std::optional<RecordedMazeChange> recordedMazeChange(const SessionEvent& event,
                                                     const QString& atKey, QString* error);

} // namespace coopdyna
