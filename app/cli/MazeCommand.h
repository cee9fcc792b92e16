// `coopdyna-cli maze generate`: writes seeded random, perfect or rooms mazes as .maze files.
#pragma once

#include <QStringList>

namespace coopdyna::cli {

int runMazeCommand(const QStringList& args);

} // namespace coopdyna::cli
