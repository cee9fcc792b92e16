// Maze editing through the arena view: a drag paints cells as one undo step; goal, homes and size
// too.
#include "ArenaView.h"
#include "MazeDocument.h"

#include <QApplication>
#include <QSignalSpy>
#include <QTest>
#include <QWheelEvent>

using namespace coopdyna;

namespace {

// The widget pixel at the centre of a cell, as the view currently draws it.
QPoint centreOf(const ArenaView& view, Cell c) {
    const double s = view.maze().cellSide();
    return view.groundToWidget().map(QPointF((c.col + 0.5) * s, (c.row + 0.5) * s)).toPoint();
}

} // namespace

class MazeEditingTest : public QObject {
    Q_OBJECT

    MazeDocument document_;
    std::unique_ptr<ArenaView> view_;

private slots:
    void init() {
        Maze m(5, 6, 0.25);
        m.setGoal({4, 5});
        m.setMarkedHome(1, Cell{0, 0});
        document_.setRunGoing(false);
        document_.reset(m, QString());
        view_ = std::make_unique<ArenaView>();
        view_->resize(600, 500);
        view_->setMaze(document_.maze());
        connect(view_.get(), &ArenaView::strokeStarted, &document_, &MazeDocument::beginStroke);
        connect(view_.get(), &ArenaView::cellPainted, &document_, &MazeDocument::paintCell);
        connect(view_.get(), &ArenaView::strokeFinished, &document_, &MazeDocument::endStroke);
        connect(view_.get(), &ArenaView::goalPicked, &document_, &MazeDocument::setGoal);
        connect(&document_, &MazeDocument::mazeChanged, view_.get(),
                [this] { view_->setMaze(document_.maze()); });
    }

    void cleanup() { view_.reset(); }

    void dragPaintsCellsAndUndoRestoresThem() {
        const Maze before = document_.maze();
        view_->setTool(MazeTool::Obstacle);
        QTest::mousePress(view_.get(), Qt::LeftButton, {}, centreOf(*view_, {2, 1}));
        QTest::mouseMove(view_.get(), centreOf(*view_, {2, 2}));
        QTest::mouseMove(view_.get(), centreOf(*view_, {2, 3}));
        QTest::mouseRelease(view_.get(), Qt::LeftButton, {}, centreOf(*view_, {2, 3}));
        for (int c = 1; c <= 3; ++c)
            QVERIFY(document_.maze().isObstacle({2, c}));
        QVERIFY(!document_.maze().isObstacle({2, 0}));
        QVERIFY(!document_.maze().isObstacle({2, 4}));
        QCOMPARE(document_.undoStack()->count(), 1); // one stroke, one undo step
        QVERIFY(document_.modified());
        document_.undoStack()->undo();
        QVERIFY(document_.maze() == before);
        document_.undoStack()->redo();
        QVERIFY(document_.maze().isObstacle({2, 2}));
    }

    void rightButtonErasesAndTheGoalStaysFree() {
        view_->setTool(MazeTool::Obstacle);
        QTest::mouseClick(view_.get(), Qt::LeftButton, {}, centreOf(*view_, {1, 1}));
        QVERIFY(document_.maze().isObstacle({1, 1}));
        QTest::mouseClick(view_.get(), Qt::RightButton, {}, centreOf(*view_, {1, 1}));
        QVERIFY(!document_.maze().isObstacle({1, 1}));
        QTest::mouseClick(view_.get(), Qt::LeftButton, {}, centreOf(*view_, {4, 5}));
        QVERIFY(!document_.maze().isObstacle({4, 5})); // the goal cannot be painted over
    }

    void goalToolMovesTheGoalAsOneUndoStep() {
        view_->setTool(MazeTool::Goal);
        QTest::mouseClick(view_.get(), Qt::LeftButton, {}, centreOf(*view_, {3, 2}));
        QCOMPARE(document_.maze().goal(), (Cell{3, 2}));
        document_.undoStack()->undo();
        QCOMPARE(document_.maze().goal(), (Cell{4, 5}));
    }

    // While a run goes (issue 29): obstacles and the goal change, each edit asked of the run's
    // check first; the size and the homes are refused with the reason; an undo or redo the run
    // cannot take is refused too; takeBack returns the document to the run's world.
    void whileARunGoesOnlyWhatTheRunTakesChanges() {
        QStringList asked;
        QString answer;
        document_.setRunGoing(true, [&](const Maze& after) {
            asked << QString::number(after.isObstacle({1, 1}));
            return answer;
        });
        QSignalSpy refused(&document_, &MazeDocument::editRefused);
        const Maze before = document_.maze();
        document_.resize(9, 9);
        document_.setHome(1, {2, 2});
        QVERIFY(document_.maze() == before);
        QCOMPARE(refused.count(), 2);
        QVERIFY(refused.at(0).at(0).toString().startsWith("Only obstacles and the goal"));
        QVERIFY(asked.isEmpty()); // refused before the run is asked
        // A stroke the run refuses: its painted cells are taken back, nothing to undo.
        answer = QStringLiteral("robot 1 stands on it");
        view_->setTool(MazeTool::Obstacle);
        QTest::mouseClick(view_.get(), Qt::LeftButton, {}, centreOf(*view_, {1, 1}));
        QVERIFY(document_.maze() == before);
        QCOMPARE(document_.undoStack()->count(), 0);
        QCOMPARE(refused.last().at(0).toString(), answer);
        // One it takes: one undo step; its undo is asked too.
        answer.clear();
        QTest::mouseClick(view_.get(), Qt::LeftButton, {}, centreOf(*view_, {1, 1}));
        QVERIFY(document_.maze().isObstacle({1, 1}));
        QCOMPARE(document_.undoStack()->count(), 1);
        answer = QStringLiteral("not now");
        document_.undo();
        QVERIFY(document_.maze().isObstacle({1, 1}));
        QCOMPARE(refused.last().at(0).toString(), answer);
        answer.clear();
        document_.undo();
        QVERIFY(!document_.maze().isObstacle({1, 1}));
        document_.redo();
        QVERIFY(document_.maze().isObstacle({1, 1}));
        // The run refused it after all (the team moved): back to the run's world, by its undo.
        document_.takeBack(before);
        QVERIFY(document_.maze() == before);
        QCOMPARE(document_.undoStack()->index(), 0);
        document_.setRunGoing(false);
        document_.resize(9, 9);
        QCOMPARE(document_.maze().rows(), 9);
    }

    void resizeKeepsWhatFitsAndUndoes() {
        document_.beginStroke();
        document_.paintCell({1, 1}, true);
        document_.paintCell({3, 4}, true);
        document_.endStroke();
        document_.resize(3, 3);
        QCOMPARE(document_.maze().rows(), 3);
        QCOMPARE(document_.maze().cols(), 3);
        QVERIFY(document_.maze().isObstacle({1, 1}));
        QCOMPARE(document_.maze().goal(), (Cell{2, 2})); // clamped into the grid
        document_.undoStack()->undo();
        QCOMPARE(document_.maze().rows(), 5);
        QVERIFY(document_.maze().isObstacle({3, 4}));
        QCOMPARE(document_.maze().goal(), (Cell{4, 5}));
    }

    void wheelZoomsAboutTheCursorAndMiddleDragPans() {
        const QPoint cursor = centreOf(*view_, {1, 4});
        const QPoint elsewhere = centreOf(*view_, {4, 0});
        QWheelEvent zoomIn(QPointF(cursor), QPointF(view_->mapToGlobal(cursor)), QPoint(),
                           QPoint(0, 480), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
        QApplication::sendEvent(view_.get(), &zoomIn);
        QCOMPARE(*view_->cellAt(QPointF(cursor)),
                 (Cell{1, 4})); // the cell under the cursor stays put
        QVERIFY(view_->cellAt(QPointF(elsewhere)) !=
                std::optional<Cell>(Cell{4, 0})); // the rest grew
        const std::optional<Cell> before = view_->cellAt(QPointF(300, 250));
        QTest::mousePress(view_.get(), Qt::MiddleButton, {}, QPoint(300, 250));
        QTest::mouseMove(view_.get(), QPoint(300 + 2 * 200, 250));
        QTest::mouseRelease(view_.get(), Qt::MiddleButton, {}, QPoint(300 + 2 * 200, 250));
        QVERIFY(view_->cellAt(QPointF(300, 250)) != before);
        view_->resetZoom();
        QCOMPARE(*view_->cellAt(QPointF(elsewhere)), (Cell{4, 0}));
        QVERIFY(document_.undoStack()->count() == 0); // looking is not editing
    }
};

QTEST_MAIN(MazeEditingTest)
#include "MazeEditingTest.moc"
