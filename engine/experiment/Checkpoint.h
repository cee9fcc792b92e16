// A checkpoint of a grid-executor run: every robot's learned tables, map, position and progress, as
// text that a crash cannot leave half-parsed (the caller writes it atomically).
#pragma once

#include "experiment/GridExecutor.h"

#include <stdexcept>
#include <string>
#include <string_view>

namespace coopdyna {

class CheckpointError : public std::runtime_error {
public:
    CheckpointError(const std::string& source, int line, int column, const std::string& what);
};

// The text of the executor's state. Restoring it continues the run exactly where it was, with the
// same random streams; only the deadlock rule's short-lived state (a joint plan being played)
// starts afresh.
std::string writeCheckpoint(const GridExecutor& executor);

// Restores `text` into `executor`, which must be built for the same maze size and robot count.
// Throws CheckpointError (with line and column) and leaves `executor` unchanged on any problem.
void restoreCheckpoint(GridExecutor& executor, std::string_view text, const std::string& source);

} // namespace coopdyna
