// One undoable maze edit: the maze before and after (a maze is small; whole copies keep undo
// exact).
#pragma once

#include "grid/Maze.h"

#include <QUndoCommand>

namespace coopdyna {

class MazeDocument;

class MazeEditCommand : public QUndoCommand {
public:
    MazeEditCommand(MazeDocument& document, Maze before, Maze after, const QString& text);
    void undo() override;
    void redo() override;
    const Maze& before() const { return before_; }
    const Maze& after() const { return after_; }

private:
    MazeDocument& document_;
    Maze before_;
    Maze after_;
};

} // namespace coopdyna
