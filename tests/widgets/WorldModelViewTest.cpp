// A robot's world-model panel shows what that robot knows, not the true maze (paper, Figure 5).
#include "WorldModelView.h"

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
};

QTEST_MAIN(WorldModelViewTest)
#include "WorldModelViewTest.moc"
