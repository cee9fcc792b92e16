// A checkpoint of a grid-executor run: every robot's learned tables, map, position and progress, as
// text that a crash cannot leave half-parsed (the caller writes it atomically).
#pragma once

#include "experiment/GridExecutor.h"
#include "plugins/StateText.h"

#include <string>
#include <string_view>

namespace coopdyna {

// The text of the executor's state (format 2): everything that decides the rest of the run, so
// restoring it continues the run exactly where it was: the robots' learners (with the prioritized
// planner's queue) and random streams, the channel's stream, the deadlock rule's memory and the
// joint plan it is playing, the run and tick (docs/reliability.md, "Crash safety"). A run with
// scripted changes or a step budget, or whose world was changed (GridExecutor::changeMaze), also
// keeps the world as it is and the team's real steps (an optional `world` line: checkpoints of
// other runs are as before, and those written before it read as they did).
std::string writeCheckpoint(const GridExecutor& executor);

// Restores `text` into `executor`, which must be built for the same maze size and robot count.
// Throws CheckpointError (with line and column) and leaves `executor` unchanged on any problem; a
// checkpoint of format 1 (older, without the deadlock rule's and the queue's state) is refused.
void restoreCheckpoint(GridExecutor& executor, std::string_view text, const std::string& source);

} // namespace coopdyna
