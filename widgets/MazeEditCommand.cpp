#include "MazeEditCommand.h"

#include "MazeDocument.h"

namespace coopdyna {

MazeEditCommand::MazeEditCommand(MazeDocument& document, Maze before, Maze after,
                                 const QString& text)
    : QUndoCommand(text), document_(document), before_(std::move(before)),
      after_(std::move(after)) {}

void MazeEditCommand::undo() {
    document_.apply(before_);
}

void MazeEditCommand::redo() {
    document_.apply(after_);
}

} // namespace coopdyna
