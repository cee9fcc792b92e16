// `coopdyna-cli replay SESSION`: a recorded session re-derived decision by decision and checked
// (--verify), and the team at a moment shown (--snapshot), exported (--export-tables) or filmed
// (--video) (docs/recording.md).
#pragma once

#include <QStringList>

namespace coopdyna::cli {

int runReplayCommand(const QStringList& args);

} // namespace coopdyna::cli
