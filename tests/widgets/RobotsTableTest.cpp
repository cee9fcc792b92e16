// The robots table at the main window's default size (issue 27: Link, Last command, Rate and
// Planning were behind a horizontal scroll bar): every watched column lies inside the viewport
// and is wide enough for its text, with the widest texts a rig run shows; the other columns are
// chosen from the header's context menu, and the choice is kept.
#include "MainWindow.h"
#include "RobotsTableModel.h"
#include "RobotsTableView.h"
#include "files/MazeFile.h"
#include "learning/WorldModel.h"
#include "support/ShippedMaze.h"
#include "support/TestSettings.h"

#include <QAction>
#include <QDockWidget>
#include <QHeaderView>
#include <QMenu>
#include <QScrollBar>
#include <QTemporaryDir>
#include <QTest>

using namespace coopdyna;

namespace {

Maze paperMaze() {
    return testing::mazeOrFail(QStringLiteral(COOPDYNA_MAZE_DIR "/paper-two-robots.maze"));
}

// The widest row texts of a rig run: lost, link down, a turning drive, a fast tracker, fast
// planning and a map with cells wrong in two digits.
TeamSnapshotPtr widestRigTeam(const Maze& maze) {
    auto team = std::make_shared<TeamSnapshot>();
    team->maze = maze;
    team->rig = true;
    const int cells = maze.shape().cellCount();
    for (int id = 1; id <= 2; ++id) {
        RobotSnapshot r;
        r.id = id;
        r.trial = 12;
        r.tracked = id == 2;
        r.linkUp = false;
        r.lastCommand = "drive, turn -0.50";
        r.posesPerSecond = 154.0;
        r.planningPerSecond = 123456.0;
        // It believes every cell free: each obstacle of the maze is a cell it has wrong.
        r.knowledge.assign(static_cast<std::size_t>(cells),
                           static_cast<std::uint8_t>(CellKnowledge::Free));
        r.arrows.assign(static_cast<std::size_t>(cells), kNoArrow);
        team->robots.push_back(r);
    }
    return team;
}

} // namespace

class RobotsTableTest : public QObject {
    Q_OBJECT

    QTemporaryDir tmp_;

    GuiOptions options() const {
        GuiOptions o;
        o.recordDir = tmp_.filePath(QStringLiteral("session"));
        o.screenshot = tmp_.filePath(QStringLiteral("unused.png")); // no settings written
        o.grid = true; // idle: nothing replaces the rows the test puts in the table
        return o;
    }

private slots:
    void initTestCase() {
        QVERIFY(tmp_.isValid());
        coopdyna::testing::useTestSettings();
    }

    void theWatchedColumnsAreVisibleAtTheDefaultSize() {
        MainWindow window(options(), paperMaze(), QString());
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QCOMPARE(window.size(), QSize(1440, 900)); // the default size (no saved geometry)
        auto* table = window.findChild<RobotsTableView*>();
        QVERIFY(table);
        QVERIFY(table->isVisible()); // the Robots tab is the raised one
        const TeamSnapshotPtr team = widestRigTeam(paperMaze());
        QVERIFY(staleKnowledge(team->robots[0], team->maze).count() >= 10);
        window.robotsModel()->setTeam(team);
        QHeaderView* header = table->horizontalHeader();
        const auto problems = [&] {
            QStringList out;
            const int viewport = table->viewport()->width();
            for (int c : RobotsTableView::importantColumns()) {
                const QString name = window.robotsModel()->headerData(c, Qt::Horizontal).toString();
                const int at = header->sectionViewportPosition(c);
                const int size = header->sectionSize(c);
                if (header->isSectionHidden(c) || at < 0 || at + size > viewport)
                    out << QStringLiteral("%1 at %2+%3 outside 0..%4")
                               .arg(name)
                               .arg(at)
                               .arg(size)
                               .arg(viewport);
                else if (size < static_cast<QAbstractItemView*>(table)->sizeHintForColumn(c) ||
                         size < header->sectionSizeHint(c))
                    out << QStringLiteral("%1 is %2 px, its text needs %3")
                               .arg(name)
                               .arg(size)
                               .arg(std::max(
                                   static_cast<QAbstractItemView*>(table)->sizeHintForColumn(c),
                                   header->sectionSizeHint(c)));
            }
            return out.join(QStringLiteral("; "));
        };
        QTRY_VERIFY2(problems().isEmpty(), qPrintable(problems()));
        QCOMPARE(header->offset(), 0); // not scrolled there: they are where the table opens
        // With the default columns nothing is left to scroll to.
        QVERIFY(!table->horizontalScrollBar()->isVisible());
        QCOMPARE(window.robotsModel()->index(0, RobotsTableModel::Command).data().toString(),
                 QStringLiteral("drive, turn -0.50"));
        // The full text of each cell is its tooltip (an elided one can be read).
        QCOMPARE(
            window.robotsModel()->index(0, RobotsTableModel::Rate).data(Qt::ToolTipRole).toString(),
            QStringLiteral("154.0 poses/s"));
    }

    // Hidden columns come back from the header's context menu; a watched one cannot be hidden; the
    // choice is kept for the next window.
    void theHeaderMenuShowsAndHidesColumnsAndTheChoiceIsKept() {
        RobotsTableModel model;
        model.setTeam(widestRigTeam(paperMaze()));
        {
            RobotsTableView table(&model);
            QHeaderView* header = table.horizontalHeader();
            for (int c : RobotsTableView::defaultHiddenColumns())
                QVERIFY(header->isSectionHidden(c));
            QMenu* menu = table.columnsMenu();
            emit menu->aboutToShow();
            QAction* cell = menu->findChild<QAction*>(
                QStringLiteral("robots-column-%1").arg(RobotsTableModel::Position));
            QVERIFY(cell && cell->isCheckable() && !cell->isChecked());
            cell->trigger();
            QVERIFY(!header->isSectionHidden(RobotsTableModel::Position));
            QAction* link = menu->findChild<QAction*>(
                QStringLiteral("robots-column-%1").arg(RobotsTableModel::Link));
            QVERIFY(link && !link->isEnabled()); // watched: always shown
            table.setColumnShown(RobotsTableModel::Link, false);
            QVERIFY(!header->isSectionHidden(RobotsTableModel::Link));
            table.setColumnShown(RobotsTableModel::Leg, false);
            QVERIFY(header->isSectionHidden(RobotsTableModel::Leg));
        }
        RobotsTableView again(&model);
        QVERIFY(!again.horizontalHeader()->isSectionHidden(RobotsTableModel::Position));
        QVERIFY(again.horizontalHeader()->isSectionHidden(RobotsTableModel::Leg));
        QVERIFY(again.horizontalHeader()->isSectionHidden(RobotsTableModel::Colour));
    }
};

QTEST_MAIN(RobotsTableTest)
#include "RobotsTableTest.moc"
