// `--change STEP:FILE.maze` (experiment) and a sweep's "changes": scripted changes of the world.
#pragma once

#include "experiment/ExperimentConfig.h"

#include <string>
#include <vector>

namespace coopdyna::cli {

// Parses "STEP:FILE" (STEP a whole number of the team's real steps, FILE a .maze or .map) and
// loads the maze. Throws BadInput naming `what` (the option or the config key) and the problem:
// the maze file's own errors as FILE:LINE:COLUMN.
WorldChange parseWorldChange(const std::string& text, const std::string& what);

// The changes in order of their steps (the order given among equal steps).
std::vector<WorldChange> parseWorldChanges(const std::vector<std::string>& texts,
                                           const std::string& what);

} // namespace coopdyna::cli
