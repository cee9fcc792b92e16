// `coopdyna-cli experiment`: headless runs of the grid executor, with CSV, trace and a summary
// table.
#pragma once

#include <QStringList>

namespace coopdyna::cli {

int runExperimentCommand(const QStringList& args);

} // namespace coopdyna::cli
