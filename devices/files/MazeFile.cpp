#include "files/MazeFile.h"

#include "files/TextFileReader.h"
#include "grid/MazeFormat.h"

#include <QFileInfo>
#include <QSaveFile>

namespace coopdyna {

MazeLoad loadMovingAiMapFile(const QString& path, const MapEndpoints& endpoints) {
    MazeLoad out;
    const TextFile file = readTextFile(path);
    if (!file.error.empty()) {
        out.error = file.error;
        return out;
    }
    try {
        out.maze = parseMovingAiMap(file.text, path.toStdString(),
                                    QFileInfo(path).completeBaseName().toStdString(), endpoints);
    } catch (const MapFormatError& e) {
        out.error = e.what();
    }
    return out;
}

MazeLoad loadMazeFile(const QString& path) {
    if (path.endsWith(QLatin1String(".map"), Qt::CaseInsensitive)) return loadMovingAiMapFile(path);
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
