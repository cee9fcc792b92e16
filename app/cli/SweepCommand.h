// `coopdyna-cli sweep`: runs a sweep's jobs on all cores into one tidy CSV, resumable.
#pragma once

#include <QStringList>

namespace coopdyna::cli {

int runSweepCommand(const QStringList& args);

} // namespace coopdyna::cli
