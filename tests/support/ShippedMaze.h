// A test's maze from a file it relies on (a shipped maze): the maze, or the test ends naming the
// file's problem.
#pragma once

#include "files/MazeFile.h"

#include <QString>
#include <QtGlobal>

namespace coopdyna::testing {

inline Maze mazeOrFail(const QString& path) {
    const MazeLoad load = loadMazeFile(path);
    if (!load.maze) qFatal("%s", load.error.c_str());
    return *load.maze;
}

} // namespace coopdyna::testing
