// The maze the operator edits: the current Maze, its file, and the undo history of its edits.
#pragma once

#include "grid/Maze.h"

#include <QObject>
#include <QString>
#include <QUndoStack>
#include <functional>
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

    // Edits; each is one undo step. While a run goes they are asked first (setRunGoing).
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

    // While a run is going only obstacles and the goal may change (issue 29), and each edit, undo
    // or redo is first asked of `check` (the maze it would give; a non-empty answer refuses it:
    // editRefused, nothing changes). Edits of the size, cell side, name or homes are refused.
    void setRunGoing(bool going, std::function<QString(const Maze& after)> check = {});
    bool runGoing() const { return runGoing_; }
    // A paint stroke is under way (its cells are shown, not yet one undo step).
    bool stroking() const { return strokeBefore_.has_value(); }
    // The undo stack's undo and redo, refused (editRefused) where a run cannot take them.
    void undo();
    void redo();
    // The run refused the last edit: the document goes back to `running`, the world the run has
    // (that edit's undo step is taken back; otherwise one step makes it so).
    void takeBack(const Maze& running);

    // Used by MazeEditCommand only.
    void apply(const Maze& maze);

signals:
    void mazeChanged();
    void pathChanged(const QString& path);
    void editRefused(const QString& why);

private:
    void edit(const Maze& after, const QString& text);
    // Empty when the run can take `after`; why not otherwise.
    QString runRefusal(const Maze& after) const;

    Maze maze_;
    QUndoStack undo_;
    QString path_;
    bool runGoing_ = false;
    std::function<QString(const Maze&)> runCheck_;
    std::optional<Maze> strokeBefore_;
};

} // namespace coopdyna
