// Follow a robot (issue 27: on a 64x64 maze robots were 5 px dots): the arena view keeps the
// followed robot's disc at its centre at a readable zoom, top-down and over the camera image, and
// draws every robot at a minimum size.
#include "ArenaView.h"
#include "RobotColours.h"
#include "vision/SimulatedCamera.h"

#include <QLineF>
#include <QMenu>
#include <QTest>
#include <QToolBar>
#include <QToolButton>
#include <algorithm>
#include <climits>

using namespace coopdyna;

namespace {

// The bounding box of the pixels painted exactly in `colour` (a robot's disc is filled with it).
QRect colourBox(const QImage& image, const QColor& colour) {
    const QRgb want = colour.rgb();
    int left = INT_MAX, top = INT_MAX, right = -1, bottom = -1;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
            if ((image.pixel(x, y) & 0xffffffu) == (want & 0xffffffu)) {
                left = std::min(left, x);
                right = std::max(right, x);
                top = std::min(top, y);
                bottom = std::max(bottom, y);
            }
    return right < 0 ? QRect() : QRect(QPoint(left, top), QPoint(right, bottom));
}

} // namespace

class ArenaFollowTest : public QObject {
    Q_OBJECT

private slots:
    // Issue 27: on a 64x64 maze robots were 5 px dots. A robot's disc has a minimum size; following
    // robot 2 puts its disc at the view's centre at a readable zoom, and keeps it there when it
    // moves and when the operator zooms; the view's own toolbar offers it; a pan ends it.
    void followingARobotOnA64x64MazeKeepsItCentredAndReadable() {
        Maze maze(64, 64, 0.25);
        maze.setGoal({63, 63});
        auto team = std::make_shared<TeamSnapshot>();
        team->maze = maze;
        for (const auto& [id, cell] : {std::pair{1, Cell{5, 5}}, std::pair{2, Cell{40, 12}}}) {
            RobotSnapshot r;
            r.id = id;
            r.position = cell;
            r.home = cell;
            team->robots.push_back(r);
        }
        ArenaView view;
        view.resize(720, 560);
        view.setMaze(maze);
        view.setLayers(ArenaLayer::Grid | ArenaLayer::Obstacles | ArenaLayer::Robots);
        view.setTeam(team);
        const QColor colour = robotColour(2);
        const double side = maze.cellSide();
        const auto cellPx = [&] {
            const QTransform t = view.groundToWidget();
            return QLineF(t.map(QPointF(0, 0)), t.map(QPointF(side, 0))).length();
        };
        QVERIFY2(cellPx() < 10, qPrintable(QString::number(cellPx()))); // the whole maze: small
        // Unfollowed, the disc is already at its minimum size (0.34 of a cell would be 5 px).
        QRect disc = colourBox(view.grab().toImage(), colour);
        QVERIFY2(disc.width() >= 2 * ArenaView::kMinRobotRadiusPx - 3,
                 qPrintable(QString::number(disc.width())));

        const QPointF centre(view.width() / 2.0, view.height() / 2.0);
        const auto centred = [&](const QString& when) {
            const QRect box = colourBox(view.grab().toImage(), colour);
            const QString what = QStringLiteral("%1: disc %2x%3 at (%4, %5), centre (%6, %7)")
                                     .arg(when)
                                     .arg(box.width())
                                     .arg(box.height())
                                     .arg(QRectF(box).center().x())
                                     .arg(QRectF(box).center().y())
                                     .arg(centre.x())
                                     .arg(centre.y());
            if (QLineF(QRectF(box).center(), centre).length() > 2.5) return what;
            if (box.width() < 16 || box.height() < 16) return what; // a readable disc
            return QString();
        };
        // Chosen from the view's own toolbar.
        auto* follow = view.viewBar()->findChild<QToolButton*>(QStringLiteral("arena-follow"));
        QVERIFY(follow && follow->menu());
        emit follow->menu()->aboutToShow();
        auto* robot2 = follow->menu()->findChild<QAction*>(QStringLiteral("follow-robot-2"));
        QVERIFY(robot2);
        robot2->trigger();
        QCOMPARE(view.followRobot(), std::optional<int>(2));
        QVERIFY2(cellPx() >= ArenaView::kFollowCellPx - 0.5, qPrintable(QString::number(cellPx())));
        QString problem = centred(QStringLiteral("followed"));
        QVERIFY2(problem.isEmpty(), qPrintable(problem));

        // It moves: a new cell, then a tracked pose between cells (the rig).
        auto moved = std::make_shared<TeamSnapshot>(*team);
        moved->robots[1].position = {47, 30};
        view.setTeam(moved);
        problem = centred(QStringLiteral("moved to (47, 30)"));
        QVERIFY2(problem.isEmpty(), qPrintable(problem));
        auto tracked = std::make_shared<TeamSnapshot>(*moved);
        tracked->robots[1].groundPose = GroundPose{30.3 * side, 47.8 * side, 0.7};
        view.setTeam(tracked);
        problem = centred(QStringLiteral("tracked between cells"));
        QVERIFY2(problem.isEmpty(), qPrintable(problem));
        QVERIFY(
            QLineF(view.groundToWidget().map(QPointF(30.3 * side, 47.8 * side)), centre).length() <
            0.5);

        // + zooms in about it; it stays centred.
        const double before = view.zoom();
        QTest::keyClick(&view, Qt::Key_Plus);
        QVERIFY(view.zoom() > before * 1.2);
        problem = centred(QStringLiteral("zoomed in"));
        QVERIFY2(problem.isEmpty(), qPrintable(problem));

        // The view's menu (its context menu with the Look tool) offers the same: Nobody ends it.
        QMenu* menu = view.viewMenu();
        QVERIFY(
            menu->findChild<QAction*>(QStringLiteral("arena-zoom-in")) ||
            menu->actions().contains(view.findChild<QAction*>(QStringLiteral("arena-zoom-in"))));
        QMenu* followMenu = nullptr;
        for (QAction* a : menu->actions())
            if (a->menu()) followMenu = a->menu();
        QVERIFY(followMenu);
        emit followMenu->aboutToShow();
        QVERIFY(followMenu->findChild<QAction*>(QStringLiteral("follow-robot-1")));
        followMenu->actions().front()->trigger(); // Nobody
        QVERIFY(!view.followRobot());
        robot2->trigger(); // the toolbar's entry again
        QVERIFY(view.followRobot());

        // A pan (middle button) ends following, and the view does not jump.
        const QPointF at = view.groundToWidget().map(QPointF(30.3 * side, 47.8 * side));
        QTest::mousePress(&view, Qt::MiddleButton, {}, QPoint(300, 300));
        QTest::mouseRelease(&view, Qt::MiddleButton, {}, QPoint(300, 300));
        QVERIFY(!view.followRobot());
        QVERIFY(QLineF(view.groundToWidget().map(QPointF(30.3 * side, 47.8 * side)), at).length() <
                0.5);
        auto away = std::make_shared<TeamSnapshot>(*tracked);
        away->robots[1].groundPose.reset();
        away->robots[1].position = {10, 50};
        view.setTeam(away); // no longer followed: it leaves the centre
        QVERIFY(!centred(QStringLiteral("unfollowed")).isEmpty());
    }

    // Over the camera image (the rig), through a wide-angle lens: the followed robot's tracked pose
    // is drawn at the view's centre, zoomed in to a readable cell, and stays there as it moves.
    void followingARobotOverTheCameraImageKeepsItsTrackedPoseCentred() {
        Maze maze(16, 24, 0.2);
        SimulatedCameraOptions options;
        options.width = 640;
        options.height = 360;
        options.noiseSigma = 0;
        options.lensK1 = -0.2;
        const SimulatedCamera camera(maze, defaultRobotMarkerConfig(), options);
        const cv::Mat bgr = camera.render({}, 0);
        const QImage frame =
            QImage(bgr.data, bgr.cols, bgr.rows, int(bgr.step), QImage::Format_BGR888)
                .convertToFormat(QImage::Format_RGB32);
        ArenaView view;
        view.resize(640, 360);
        view.setMaze(maze);
        view.setCameraFrame(frame);
        view.setGroundMap(camera.groundMap());
        QVERIFY(view.cameraMode() && view.groundToDevice().curved());
        auto team = std::make_shared<TeamSnapshot>();
        team->maze = maze;
        team->rig = true;
        for (int id = 1; id <= 2; ++id) {
            RobotSnapshot r;
            r.id = id;
            r.position = {2, 2 + 18 * (id - 1)};
            r.groundPose =
                GroundPose{(r.position.col + 0.3) * 0.2, (r.position.row + 0.6) * 0.2, 0};
            team->robots.push_back(r);
        }
        view.setTeam(team);
        view.setFollowRobot(2);
        const QPointF centre(view.width() / 2.0, view.height() / 2.0);
        const auto at = [&](const TeamSnapshot& t) {
            const GroundPose& g = *t.robots[1].groundPose;
            return view.groundToDevice().map(QPointF(g.x, g.y));
        };
        QVERIFY2(QLineF(at(*team), centre).length() < 0.5,
                 qPrintable(QStringLiteral("(%1, %2)").arg(at(*team).x()).arg(at(*team).y())));
        const GroundToDevice device = view.groundToDevice();
        const QPointF g(team->robots[1].groundPose->x, team->robots[1].groundPose->y);
        QVERIFY(QLineF(device.map(g), device.map(g + QPointF(0.2, 0))).length() >=
                ArenaView::kFollowCellPx - 1);
        QRect disc = colourBox(view.grab().toImage(), robotColour(2));
        QVERIFY(QLineF(QRectF(disc).center(), centre).length() <= 2.5);
        auto moved = std::make_shared<TeamSnapshot>(*team);
        moved->robots[1].groundPose = GroundPose{1.1, 2.9, 1.0}; // towards the image's corner
        view.setTeam(moved);
        QVERIFY(QLineF(at(*moved), centre).length() < 0.5);
        disc = colourBox(view.grab().toImage(), robotColour(2));
        QVERIFY(QLineF(QRectF(disc).center(), centre).length() <= 2.5);
    }
};

QTEST_MAIN(ArenaFollowTest)
#include "ArenaFollowTest.moc"
