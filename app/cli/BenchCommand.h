// `coopdyna-cli bench`: measurements of the rig's parts (`bench radio`: commands per second per
// robot).
#pragma once

#include <QStringList>

namespace coopdyna::cli {

int runBenchCommand(const QStringList& args);

} // namespace coopdyna::cli
