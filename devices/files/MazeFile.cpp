#include "files/MazeFile.h"

#include "files/TextFileReader.h"
#include "grid/MazeFormat.h"

#include <QSaveFile>

namespace coopdyna {

MazeLoad loadMazeFile(const QString& path) {
    MazeLoad out;
    const TextFile file = readTextFile(path);
    if (!file.error.empty()) {
        out.error = file.error;
        return out;
    }
    try {
        out.maze = parseMaze(file.text, path.toStdString());
    } catch (const MazeFormatError& e) {
        out.error = e.what();
    }
    return out;
}

std::string saveMazeFile(const Maze& maze, const QString& path) {
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly))
        return path.toStdString() + ": cannot write: " + file.errorString().toStdString();
    const std::string text = formatMaze(maze);
    file.write(text.data(), static_cast<qint64>(text.size()));
    if (!file.commit())
        return path.toStdString() + ": cannot write: " + file.errorString().toStdString();
    return {};
}

} // namespace coopdyna
