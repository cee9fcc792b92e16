// A robot's world-model panel shows what that robot knows, not the true maze (paper, Figure 5).
#include "WorldModelView.h"

#include "RobotsTableModel.h"
#include "learning/WorldModel.h"

#include <QTest>

using namespace coopdyna;

namespace {

QColor pixelIn(const QImage& image, const WorldModelView& view, double side, Cell c,
               double fx = 0.5, double fy = 0.5) {
    const QPointF p = view.groundToWidget().map(QPointF((c.col + fx) * side, (c.row + fy) * side));
    return image.pixelColor(p.toPoint());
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
        QCOMPARE(model.headerData(RobotsTableModel::Stale, Qt::Horizontal).toString(),
                 QStringLiteral("Map wrong"));
        QCOMPARE(model.index(0, RobotsTableModel::Stale).data().toString(),
                 QStringLiteral("2 (1 blocked, 1 free)"));
    }
};

QTEST_MAIN(WorldModelViewTest)
#include "WorldModelViewTest.moc"
