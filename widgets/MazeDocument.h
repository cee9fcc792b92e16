// The maze the operator edits: the current Maze, its file, and the undo history of its edits.
#pragma once

#include "grid/Maze.h"

#include <QObject>
#include <QString>
#include <QUndoStack>
#include <optional>

namespace coopdyna {

class MazeDocument : public QObject {
    Q_OBJECT
public:
    explicit MazeDocument(QObject* parent = nullptr);

    const Maze& maze() const { return maze_; }
    QUndoStack* undoStack() { return &undo_; }
    const QString& path() const { return path_; }
    bool modified() const { return !undo_.isClean(); }

    // Replaces the whole document (a file was opened): clears the history.
    void reset(const Maze& maze, const QString& path);
    void setPath(const QString& path);
    void markSaved() { undo_.setClean(); }

    // Edits; each is one undo step. They do nothing while the document is locked (a trial runs).
    void setGoal(Cell cell);
    void setHome(int robot, Cell cell);
    void resize(int rows, int cols);
    void setCellSide(double metres);
    void setName(const QString& name);

    // A paint stroke: cells change at once for feedback; the stroke becomes one undo step at its
    // end.
    void beginStroke();
    void paintCell(Cell cell, bool obstacle);
    void endStroke();

    void setLocked(bool locked) { locked_ = locked; }
    bool locked() const { return locked_; }

    // Used by MazeEditCommand only.
    void apply(const Maze& maze);

signals:
    void mazeChanged();
    void pathChanged(const QString& path);

private:
    void edit(const Maze& after, const QString& text);

    Maze maze_;
    QUndoStack undo_;
    QString path_;
    bool locked_ = false;
    std::optional<Maze> strokeBefore_;
};

} // namespace coopdyna
