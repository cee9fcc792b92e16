// `coopdyna-cli run`: trials on the closed-loop rig (simulated in-process, or hardware), CSV as
// `experiment`.
#pragma once

#include <QStringList>

namespace coopdyna::cli {

int runRigCommand(const QStringList& args);

} // namespace coopdyna::cli
