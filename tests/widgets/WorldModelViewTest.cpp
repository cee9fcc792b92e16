// A robot's world-model panel shows what that robot knows, not the true maze (paper, Figure 5),
// and stays readable on a large maze: whole headers, markers of a minimum size, a large view.
#include "WorldModelView.h"

#include "RobotColours.h"
#include "RobotsTableModel.h"
#include "WorldModelsPanel.h"
#include "learning/WorldModel.h"

#include <QDialog>
#include <QLineF>
#include <QTest>
#include <algorithm>
#include <climits>

using namespace coopdyna;

namespace {

QColor pixelIn(const QImage& image, const WorldModelView& view, double side, Cell c,
               double fx = 0.5, double fy = 0.5) {
    const QPointF p = view.groundToWidget().map(QPointF((c.col + fx) * side, (c.row + fy) * side));
    return image.pixelColor(p.toPoint());
}

// The bounding box of the pixels painted exactly in `colour` within `radius` px of `around`.
QRect colourBoxNear(const QImage& image, const QColor& colour, QPointF around, int radius) {
    int left = INT_MAX, top = INT_MAX, right = -1, bottom = -1;
    const QPoint c = around.toPoint();
    for (int y = std::max(0, c.y() - radius); y <= std::min(image.height() - 1, c.y() + radius);
         ++y)
        for (int x = std::max(0, c.x() - radius); x <= std::min(image.width() - 1, c.x() + radius);
             ++x)
            if ((image.pixel(x, y) & 0xffffffu) == (colour.rgb() & 0xffffffu)) {
                left = std::min(left, x);
                right = std::max(right, x);
                top = std::min(top, y);
                bottom = std::max(bottom, y);
            }
    return right < 0 ? QRect() : QRect(QPoint(left, top), QPoint(right, bottom));
}

// A 64x64 maze, `robots` robots on trial 5 of the forward leg, each knowing the whole maze and
// the goal; robot r at home (r, 1) and standing in (30, 2r).
std::shared_ptr<TeamSnapshot> largeTeam(int robots) {
    Maze maze(64, 64, 0.25);
    maze.setGoal({50, 50});
    auto team = std::make_shared<TeamSnapshot>();
    team->maze = maze;
    const int cells = maze.shape().cellCount();
    for (int id = 1; id <= robots; ++id) {
        RobotSnapshot r;
        r.id = id;
        r.home = {id, 1};
        r.position = {30, 2 * id};
        r.trial = 5;
        r.leg = Leg::Forward;
        r.knownGoal = maze.goal();
        r.arrows.assign(static_cast<std::size_t>(cells), kNoArrow);
        r.knowledge.assign(static_cast<std::size_t>(cells),
                           static_cast<std::uint8_t>(CellKnowledge::Free));
        team->robots.push_back(r);
    }
    return team;
}

} // namespace

class WorldModelViewTest : public QObject {
    Q_OBJECT

private slots:
    void showsTheRobotsKnowledgeAndTheGoalOnlyOnceKnown() {
        Maze maze(4, 5, 0.25);
        maze.setGoal({3, 4});
        maze.setObstacle({2, 2}, true); // a true obstacle the robot has not found
        auto team = std::make_shared<TeamSnapshot>();
        team->maze = maze;
        RobotSnapshot r;
        r.id = 1;
        r.position = {0, 0};
        r.home = {0, 0};
        const int cells = maze.shape().cellCount();
        r.arrows.assign(static_cast<std::size_t>(cells), kNoArrow);
        r.knowledge.assign(static_cast<std::size_t>(cells),
                           static_cast<std::uint8_t>(CellKnowledge::Unknown));
        r.knowledge[static_cast<std::size_t>(maze.shape().indexOf({0, 1}))] =
            static_cast<std::uint8_t>(CellKnowledge::Free);
        r.knowledge[static_cast<std::size_t>(maze.shape().indexOf({1, 1}))] =
            static_cast<std::uint8_t>(CellKnowledge::Obstacle);
        team->robots.push_back(r);

        WorldModelView view(1);
        view.resize(400, 340);
        view.setHeatMap(std::nullopt);
        view.setTeam(team);
        QImage image = view.grab().toImage();
        const double s = maze.cellSide();
        const QColor known = pixelIn(image, view, s, {0, 1});
        const QColor unknown = pixelIn(image, view, s, {0, 3});
        const QColor obstacle = pixelIn(image, view, s, {1, 1});
        QVERIFY(known.lightness() > 240);                                // known free: white
        QVERIFY(unknown.lightness() > 170 && unknown.lightness() < 225); // unknown: grey
        QVERIFY(obstacle.lightness() < 50);                              // a known obstacle: black
        QCOMPARE(pixelIn(image, view, s, {2, 2}), unknown); // the unfound obstacle is unknown
        QCOMPARE(pixelIn(image, view, s, {3, 4}, 0.2, 0.2), unknown); // the goal is not known yet

        auto later = std::make_shared<TeamSnapshot>(*team);
        later->robots[0].knownGoal = Cell{3, 4};
        view.setTeam(later);
        image = view.grab().toImage();
        const QColor goal = pixelIn(image, view, s, {3, 4}, 0.2, 0.2);
        QVERIFY2(goal.green() > goal.red() + 60 && goal.green() > goal.blue() + 40,
                 qPrintable(goal.name()));
    }

    // The world changed during the run (issue 29): a cell the robot believes blocked that is now
    // free is framed green, one it believes free that is now blocked red; the robots table counts
    // them.
    void cellsTheRobotHasWrongSinceTheWorldChangedAreMarkedAndCounted() {
        Maze maze(4, 5, 0.25);
        maze.setGoal({3, 4});
        maze.setObstacle({0, 1}, true); // newly blocked; the robot had it free
        auto team = std::make_shared<TeamSnapshot>();
        team->maze = maze;
        RobotSnapshot r;
        r.id = 1;
        const int cells = maze.shape().cellCount();
        r.arrows.assign(static_cast<std::size_t>(cells), kNoArrow);
        r.knowledge.assign(static_cast<std::size_t>(cells),
                           static_cast<std::uint8_t>(CellKnowledge::Free));
        r.knowledge[static_cast<std::size_t>(maze.shape().indexOf({1, 1}))] =
            static_cast<std::uint8_t>(CellKnowledge::Obstacle); // freed since
        team->robots.push_back(r);
        const StaleKnowledge stale = staleKnowledge(team->robots[0], maze);
        QCOMPARE(stale.believedBlocked, (std::vector<Cell>{{1, 1}}));
        QCOMPARE(stale.believedFree, (std::vector<Cell>{{0, 1}}));

        WorldModelView view(1);
        view.resize(400, 340);
        view.setHeatMap(std::nullopt);
        view.setTeam(team);
        const QImage image = view.grab().toImage();
        const double s = maze.cellSide();
        // The frame runs 12 % inside the cell's edge; look along its left side.
        const auto frameColour = [&](Cell c, auto isIt) {
            for (double fx = 0.09; fx <= 0.151; fx += 0.01)
                if (isIt(pixelIn(image, view, s, c, fx, 0.5))) return true;
            return false;
        };
        QVERIFY(frameColour({1, 1}, [](QColor q) { return q.green() > q.red() + 60; }));
        QVERIFY(frameColour({0, 1}, [](QColor q) { return q.red() > q.green() + 80; }));
        QVERIFY(!frameColour({2, 3}, [](QColor q) { return q.green() > q.red() + 60; }));

        RobotsTableModel model;
        model.setTeam(team);
        QCOMPARE(model.headerData(RobotsTableModel::Stale, Qt::Horizontal).toString().simplified(),
                 QStringLiteral("Map wrong"));
        QCOMPARE(model.index(0, RobotsTableModel::Stale).data().toString(), QStringLiteral("2"));
        const QString tip =
            model.index(0, RobotsTableModel::Stale).data(Qt::ToolTipRole).toString();
        QVERIFY2(tip.contains(QStringLiteral("1 it believes blocked are free")) &&
                     tip.contains(QStringLiteral("1 it believes free are blocked")),
                 qPrintable(tip));
    }

    // Issue 27: with 8 robots on a 64x64 maze the thumbnails (two columns in the dock's 300 px) are
    // about 2 px a cell and their one-line headers were cut to "Robot 1 · trial 5, …". The robot
    // and its trial and leg are on two lines, neither elided; the tooltip has it all.
    void headersAreWholeInTheThumbnailsOfEightRobots() {
        WorldModelsPanel panel;
        panel.resize(300, 900);
        panel.setTeam(largeTeam(8));
        panel.show();
        QVERIFY(QTest::qWaitForWindowExposed(&panel));
        QCOMPARE(panel.viewCount(), 8);
        for (int id = 1; id <= 8; ++id) {
            WorldModelView* view = panel.view(id);
            QVERIFY(view);
            QVERIFY2(view->width() < 150, qPrintable(QString::number(view->width())));
            const QStringList lines = view->headerLines();
            QCOMPARE(lines.size(), 2);
            QVERIFY2(lines[0].startsWith(QStringLiteral("Robot %1").arg(id)) &&
                         !lines[0].contains(QChar(0x2026)),
                     qPrintable(lines[0]));
            QVERIFY2(lines[1].startsWith(QStringLiteral("trial 5, forward")) &&
                         !lines[1].contains(QChar(0x2026)),
                     qPrintable(lines[1]));
            QVERIFY(!view->toolTip().contains(QStringLiteral("done")));
            QVERIFY(view->toolTip().contains(QStringLiteral("Robot %1 (%2): trial 5, forward leg")
                                                 .arg(id)
                                                 .arg(robotColourName(id))));
        }
        // Finished: "trial 5, done", whole (its leg no longer matters).
        auto done = std::make_shared<TeamSnapshot>(*largeTeam(8));
        for (RobotSnapshot& r : done->robots)
            r.finished = true;
        panel.setTeam(done);
        for (int id = 1; id <= 8; ++id) {
            QCOMPARE(panel.view(id)->headerLines().value(1), QStringLiteral("trial 5, done"));
            QVERIFY(panel.view(id)->toolTip().contains(QStringLiteral("forward leg, done")));
        }
    }

    // The robot, its goal and its home are marked at a minimum size however small the cells are
    // drawn (2 px a cell here), and a double click shows the model large, following the team.
    void markersHaveAMinimumSizeAndADoubleClickEnlarges() {
        WorldModelsPanel panel;
        panel.resize(300, 900);
        auto team = largeTeam(8);
        panel.setTeam(team);
        panel.show();
        QVERIFY(QTest::qWaitForWindowExposed(&panel));
        WorldModelView* view = panel.view(3);
        const double s = team->maze.cellSide();
        const QTransform t = view->groundToWidget();
        const double cellPx = QLineF(t.map(QPointF(0, 0)), t.map(QPointF(s, 0))).length();
        QVERIFY2(cellPx < 3, qPrintable(QString::number(cellPx)));
        const QImage image = view->grab().toImage();
        const auto centreOf = [&](Cell c) {
            return t.map(QPointF((c.col + 0.5) * s, (c.row + 0.5) * s));
        };
        const QRect disc = colourBoxNear(image, robotColour(3), centreOf({30, 6}), 12);
        QVERIFY2(disc.width() >= 2 * WorldModelView::kMinRobotRadiusPx - 2,
                 qPrintable(QString::number(disc.width())));
        const QRect goal = colourBoxNear(image, QColor(34, 160, 90), centreOf({50, 50}), 12);
        QVERIFY2(goal.width() >= WorldModelView::kMinMarkerPx - 2,
                 qPrintable(QString::number(goal.width())));
        const QRect home = colourBoxNear(image, robotColour(3), centreOf({3, 1}), 12);
        QVERIFY2(home.width() >= WorldModelView::kMinMarkerPx - 2,
                 qPrintable(QString::number(home.width())));

        QVERIFY(!panel.enlarged(3));
        QTest::mouseDClick(view, Qt::LeftButton, {}, view->rect().center());
        WorldModelView* large = panel.enlarged(3);
        QVERIFY(large);
        QVERIFY(qobject_cast<QDialog*>(large->window()));
        QVERIFY(QTest::qWaitForWindowExposed(large->window()));
        QCOMPARE(large->robot(), 3);
        const QTransform lt = large->groundToWidget();
        const double largePx = QLineF(lt.map(QPointF(0, 0)), lt.map(QPointF(s, 0))).length();
        QVERIFY2(largePx >= 8, qPrintable(QString::number(largePx)));
        // It follows the team and the heat-map choice.
        auto later = std::make_shared<TeamSnapshot>(*team);
        later->robots[2].trial = 6;
        panel.setTeam(later);
        QVERIFY(large->headerLines().value(1).startsWith(QStringLiteral("trial 6")));
        panel.setHeatMap(std::nullopt);
        QCOMPARE(large->heatMap(), std::optional<Leg>());
        // Closed, it is gone; a second double click opens it again.
        large->window()->close();
        QTRY_VERIFY(!panel.enlarged(3));
        QTest::mouseDClick(view, Qt::LeftButton, {}, view->rect().center());
        QVERIFY(panel.enlarged(3));
    }
};

QTEST_MAIN(WorldModelViewTest)
#include "WorldModelViewTest.moc"
