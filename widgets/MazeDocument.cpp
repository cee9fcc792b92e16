#include "MazeDocument.h"

#include "MazeEditCommand.h"
#include "grid/MazeChange.h"

#include <algorithm>

namespace coopdyna {

MazeDocument::MazeDocument(QObject* parent) : QObject(parent), maze_(6, 8) {}

void MazeDocument::reset(const Maze& maze, const QString& path) {
    strokeBefore_.reset();
    undo_.clear();
    maze_ = maze;
    setPath(path);
    emit mazeChanged();
}

void MazeDocument::setPath(const QString& path) {
    if (path == path_) return;
    path_ = path;
    emit pathChanged(path_);
}

void MazeDocument::apply(const Maze& maze) {
    if (maze == maze_) return;
    maze_ = maze;
    emit mazeChanged();
}

void MazeDocument::setRunGoing(bool going, std::function<QString(const Maze&)> check) {
    runGoing_ = going;
    runCheck_ = going ? std::move(check) : nullptr;
}

QString MazeDocument::runRefusal(const Maze& after) const {
    if (!runGoing_) return {};
    if (!mazeChange(maze_, after))
        return tr("Only obstacles and the goal can change while a run is going: stop it (F8) to "
                  "change the size, the cell side, the name or the homes");
    return runCheck_ ? runCheck_(after) : QString();
}

void MazeDocument::undo() {
    if (!undo_.canUndo()) return;
    const auto* command = static_cast<const MazeEditCommand*>(undo_.command(undo_.index() - 1));
    if (const QString why = runRefusal(command->before()); !why.isEmpty()) {
        emit editRefused(why);
        return;
    }
    undo_.undo();
}

void MazeDocument::redo() {
    if (!undo_.canRedo()) return;
    const auto* command = static_cast<const MazeEditCommand*>(undo_.command(undo_.index()));
    if (const QString why = runRefusal(command->after()); !why.isEmpty()) {
        emit editRefused(why);
        return;
    }
    undo_.redo();
}

void MazeDocument::takeBack(const Maze& running) {
    strokeBefore_.reset();
    if (maze_ == running) return;
    const bool going = runGoing_;
    runGoing_ = false; // what the run has needs no asking
    if (undo_.canUndo() &&
        static_cast<const MazeEditCommand*>(undo_.command(undo_.index() - 1))->before() ==
            running) {
        undo_.undo();
    } else {
        undo_.push(new MazeEditCommand(*this, maze_, running, tr("Back to the run's maze")));
    }
    runGoing_ = going;
}

void MazeDocument::edit(const Maze& after, const QString& text) {
    if (after == maze_) return;
    if (const QString why = runRefusal(after); !why.isEmpty()) {
        emit editRefused(why);
        return;
    }
    undo_.push(new MazeEditCommand(*this, maze_, after, text)); // QUndoStack owns its commands
}

void MazeDocument::setGoal(Cell cell) {
    if (!maze_.contains(cell)) return;
    Maze m = maze_;
    m.setObstacle(cell, false);
    for (int r = 1; r <= kMaxMarkedHome; ++r)
        if (m.markedHome(r) == cell) m.setMarkedHome(r, std::nullopt);
    m.setGoal(cell);
    edit(m, tr("Set goal"));
}

void MazeDocument::setHome(int robot, Cell cell) {
    if (!maze_.contains(cell) || robot < 1 || robot > kMaxMarkedHome || cell == maze_.goal())
        return;
    Maze m = maze_;
    m.setObstacle(cell, false);
    for (int r = 1; r <= kMaxMarkedHome; ++r)
        if (r != robot && m.markedHome(r) == cell) m.setMarkedHome(r, std::nullopt);
    m.setMarkedHome(robot, cell);
    edit(m, tr("Set home of robot %1").arg(robot));
}

void MazeDocument::resize(int rows, int cols) {
    rows = std::clamp(rows, 1, kMaxMazeSide);
    cols = std::clamp(cols, 1, kMaxMazeSide);
    if (rows == maze_.rows() && cols == maze_.cols()) return;
    // Keeps what fits; the goal and homes that fall outside are clamped into the new grid.
    Maze m(rows, cols, maze_.cellSide());
    m.setName(maze_.name());
    for (int r = 0; r < std::min(rows, maze_.rows()); ++r)
        for (int c = 0; c < std::min(cols, maze_.cols()); ++c)
            m.setObstacle({r, c}, maze_.isObstacle({r, c}));
    auto clampCell = [&](Cell c) {
        return Cell{std::min(c.row, rows - 1), std::min(c.col, cols - 1)};
    };
    const Cell goal = clampCell(maze_.goal());
    m.setObstacle(goal, false);
    m.setGoal(goal);
    for (int r = 1; r <= kMaxMarkedHome; ++r) {
        const std::optional<Cell> h = maze_.markedHome(r);
        if (!h) continue;
        const Cell home = clampCell(*h);
        bool taken = home == goal;
        for (int q = 1; q < r; ++q)
            taken = taken || m.markedHome(q) == home;
        if (taken) continue;
        m.setObstacle(home, false);
        m.setMarkedHome(r, home);
    }
    edit(m, tr("Resize to %1 x %2").arg(rows).arg(cols));
}

void MazeDocument::setCellSide(double metres) {
    if (!(metres > 0) || metres == maze_.cellSide()) return;
    Maze m = maze_;
    m.setCellSide(metres);
    edit(m, tr("Cell side %1 m").arg(metres));
}

void MazeDocument::setName(const QString& name) {
    if (name.toStdString() == maze_.name()) return;
    Maze m = maze_;
    m.setName(name.toStdString());
    edit(m, tr("Rename"));
}

void MazeDocument::beginStroke() {
    strokeBefore_ = maze_;
}

void MazeDocument::paintCell(Cell cell, bool obstacle) {
    if (!strokeBefore_ || !maze_.contains(cell)) return;
    // The goal and the homes stay free: paint around them.
    if (obstacle && cell == maze_.goal()) return;
    for (int r = 1; r <= kMaxMarkedHome; ++r)
        if (obstacle && maze_.markedHome(r) == cell) return;
    if (maze_.isObstacle(cell) == obstacle) return;
    maze_.setObstacle(cell, obstacle);
    emit mazeChanged();
}

void MazeDocument::endStroke() {
    if (!strokeBefore_) return;
    const Maze before = std::move(*strokeBefore_);
    strokeBefore_.reset();
    if (before == maze_) return;
    if (runGoing_) {
        const Maze painted = maze_;
        maze_ = before; // the check sees the maze the run has
        if (const QString why = runRefusal(painted); !why.isEmpty()) {
            emit mazeChanged(); // the stroke's cells are taken back
            emit editRefused(why);
            return;
        }
        maze_ = painted;
    }
    // The cells are already painted; the command's first redo() sets the same maze (a no-op).
    undo_.push(new MazeEditCommand(*this, before, maze_, tr("Paint cells")));
}

} // namespace coopdyna
