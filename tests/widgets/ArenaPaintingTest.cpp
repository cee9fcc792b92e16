// What the arena painter draws: policy arrows exactly where the tables have one, and the overlay
// through a camera homography, or through a wide-angle camera's homography and lens.
#include "ArenaPainter.h"
#include "ArenaView.h"
#include "RobotColours.h"
#include "vision/SimulatedCamera.h"

#include <QFontMetrics>
#include <QLineF>
#include <QPainter>
#include <QTest>
#include <array>
#include <climits>
#include <cmath>

using namespace coopdyna;

namespace {

constexpr int kPx = 80; // pixels per cell in the test renders

bool dark(QRgb p) {
    return qRed(p) < 110 && qGreen(p) < 110 && qBlue(p) < 110;
}

// Dark pixels inside the rectangle [x0, x1) x [y0, y1), in cell-relative units (0..1) of cell c.
int darkPixels(const QImage& image, QTransform t, double side, Cell c, double x0, double y0,
               double x1, double y1) {
    const QPointF a = t.map(QPointF((c.col + x0) * side, (c.row + y0) * side));
    const QPointF b = t.map(QPointF((c.col + x1) * side, (c.row + y1) * side));
    int n = 0;
    for (int y = int(a.y()); y < int(b.y()); ++y)
        for (int x = int(a.x()); x < int(b.x()); ++x)
            n += dark(image.pixel(x, y)) ? 1 : 0;
    return n;
}

std::shared_ptr<TeamSnapshot> teamWithArrows(const Maze& maze) {
    auto team = std::make_shared<TeamSnapshot>();
    team->maze = maze;
    RobotSnapshot r;
    r.id = 1;
    r.position = {3, 0};
    r.home = {3, 0};
    r.arrows.assign(static_cast<std::size_t>(maze.shape().cellCount()), kNoArrow);
    r.arrows[static_cast<std::size_t>(maze.shape().indexOf({1, 2}))] =
        static_cast<std::int8_t>(Action::Right);
    r.arrows[static_cast<std::size_t>(maze.shape().indexOf({2, 1}))] =
        static_cast<std::int8_t>(Action::Up);
    team->robots.push_back(r);
    return team;
}

} // namespace

class ArenaPaintingTest : public QObject {
    Q_OBJECT

private slots:
    // A placement hold (issue 27): the cell each robot must be put back in is ringed in its colour
    // on the arena; an edit not yet in the run is framed amber (issue 29); neither without cause.
    void placementCellsAndWaitingEditsAreMarkedOnTheArena() {
        Maze maze(4, 4, 0.25);
        maze.setGoal({3, 3});
        auto team = teamWithArrows(maze); // robot 1 believes it is in (3, 0)
        Maze edited = maze;
        edited.setObstacle({0, 3}, true); // the document's; the run has not taken it yet
        const QTransform t = QTransform::fromScale(kPx / 0.25, kPx / 0.25);
        const auto render = [&](const TeamSnapshot& snap) {
            QImage image(4 * kPx, 4 * kPx, QImage::Format_RGB32);
            image.fill(Qt::white);
            QPainter p(&image);
            ArenaScene scene;
            scene.maze = &edited;
            scene.team = &snap;
            scene.layers = ArenaLayer::Grid;
            ArenaPainter::paint(p, t, scene);
            return image;
        };
        // Along the left side of the frame, 12 % inside the cell's edge.
        const auto framed = [&](const QImage& image, Cell c, auto isIt) {
            for (double fx = 0.09; fx <= 0.151; fx += 0.01)
                for (double fy : {0.4, 0.5, 0.6}) {
                    const QPointF q = t.map(QPointF((c.col + fx) * 0.25, (c.row + fy) * 0.25));
                    if (isIt(QColor(image.pixel(q.toPoint())))) return true;
                }
            return false;
        };
        const QColor mine = robotColour(1);
        const auto isMine = [&](QColor q) {
            return std::abs(q.red() - mine.red()) + std::abs(q.green() - mine.green()) +
                       std::abs(q.blue() - mine.blue()) <
                   60;
        };
        const auto isAmber = [](QColor q) { return q.red() > 200 && q.blue() < 80; };
        QVERIFY(!framed(render(*team), {3, 0}, isMine)); // no hold, no ring
        QVERIFY(framed(render(*team), {0, 3}, isAmber));
        team->faults.push_back({RunCause::Placement, "robot 1 is not seen"});
        QVERIFY(framed(render(*team), {3, 0}, isMine));
        team->maze = edited; // the run has the edit: nothing waits
        QVERIFY(!framed(render(*team), {0, 3}, isAmber));
    }

    void policyArrowsAreDrawnWhereTheTablesSay() {
        Maze maze(4, 4, 0.25);
        maze.setGoal({3, 3});
        const auto team = teamWithArrows(maze);
        QImage image(4 * kPx, 4 * kPx, QImage::Format_RGB32);
        image.fill(Qt::white);
        const QTransform t = QTransform::fromScale(kPx / 0.25, kPx / 0.25);
        {
            QPainter p(&image);
            ArenaScene scene;
            scene.maze = &maze;
            scene.team = team.get();
            scene.focusRobots = {1};
            scene.layers = ArenaLayer::PolicyArrows;
            ArenaPainter::paint(p, t, scene);
        }
        const double s = maze.cellSide();
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) {
                const bool expected = (r == 1 && c == 2) || (r == 2 && c == 1);
                const int n = darkPixels(image, t, s, {r, c}, 0.1, 0.1, 0.9, 0.9);
                if (expected)
                    QVERIFY2(n > 20,
                             qPrintable(QStringLiteral("no arrow in (%1,%2)").arg(r).arg(c)));
                else
                    QVERIFY2(n == 0,
                             qPrintable(QStringLiteral("an arrow in (%1,%2)").arg(r).arg(c)));
            }
        // Direction: the right arrow's head is on the right; the up arrow's head at the top.
        QVERIFY(darkPixels(image, t, s, {1, 2}, 0.62, 0.30, 0.82, 0.45) > 0);
        QCOMPARE(darkPixels(image, t, s, {1, 2}, 0.18, 0.30, 0.38, 0.45), 0);
        QVERIFY(darkPixels(image, t, s, {2, 1}, 0.30, 0.18, 0.45, 0.38) > 0);
        QCOMPARE(darkPixels(image, t, s, {2, 1}, 0.30, 0.62, 0.45, 0.82), 0);
    }

    // Over the camera the arrows are white with a dark outline: on a white floor the outline shows
    // the arrow, on a black one the arrow itself does; the top-down view's dark arrows get a light
    // outline, visible on black cells.
    void policyArrowsHaveAContrastingOutline() {
        Maze maze(4, 4, 0.25);
        maze.setGoal({3, 3});
        const auto team = teamWithArrows(maze);
        const QTransform t = QTransform::fromScale(kPx / 0.25, kPx / 0.25);
        const auto render = [&](QColor floor, bool overCamera) {
            QImage image(4 * kPx, 4 * kPx, QImage::Format_RGB32);
            image.fill(floor);
            QPainter p(&image);
            ArenaScene scene;
            scene.maze = &maze;
            scene.team = team.get();
            scene.focusRobots = {1};
            scene.layers = ArenaLayer::PolicyArrows;
            scene.overCamera = overCamera;
            ArenaPainter::paint(p, t, scene);
            return image;
        };
        const auto count = [&](const QImage& image, bool light) {
            const double s = maze.cellSide();
            const QPointF a = t.map(QPointF((2 + 0.1) * s, (1 + 0.1) * s));
            const QPointF b = t.map(QPointF((2 + 0.9) * s, (1 + 0.9) * s));
            int n = 0;
            for (int y = int(a.y()); y < int(b.y()); ++y)
                for (int x = int(a.x()); x < int(b.x()); ++x) {
                    const QRgb px = image.pixel(x, y);
                    n += light ? (qGray(px) > 200 ? 1 : 0) : (dark(px) ? 1 : 0);
                }
            return n;
        };
        // Camera mode on a white floor: dark outline pixels; on a black floor: white arrow pixels.
        QVERIFY(count(render(Qt::white, true), false) > 20);
        QVERIFY(count(render(Qt::black, true), true) > 20);
        // Top-down on a black cell: the light outline shows the dark arrow.
        QVERIFY(count(render(Qt::black, false), true) > 20);
        QVERIFY(count(render(Qt::white, false), false) > 20);
    }

    void noArrowsWhenTheLayerIsOff() {
        Maze maze(4, 4, 0.25);
        maze.setGoal({3, 3});
        const auto team = teamWithArrows(maze);
        QImage image(4 * kPx, 4 * kPx, QImage::Format_RGB32);
        image.fill(Qt::white);
        const QTransform t = QTransform::fromScale(kPx / 0.25, kPx / 0.25);
        {
            QPainter p(&image);
            ArenaScene scene;
            scene.maze = &maze;
            scene.team = team.get();
            scene.focusRobots = {1};
            scene.layers = ArenaLayer::Grid;
            ArenaPainter::paint(p, t, scene);
        }
        QCOMPARE(darkPixels(image, t, maze.cellSide(), {1, 2}, 0.1, 0.1, 0.9, 0.9), 0);
    }

    void rigRobotsAreDrawnAtTheirTrackedPose() {
        Maze maze(4, 4, 0.25);
        maze.setGoal({3, 3});
        auto team = std::make_shared<TeamSnapshot>();
        team->maze = maze;
        team->rig = true;
        RobotSnapshot r;
        r.id = 2;
        r.position = {0, 0}; // the decision cell ...
        r.groundPose =
            GroundPose{0.60, 0.40, M_PI / 2}; // ... but tracked in cell (1, 2), off its centre
        r.tracked = true;
        team->robots.push_back(r);
        QImage image(4 * kPx, 4 * kPx, QImage::Format_RGB32);
        image.fill(Qt::white);
        const QTransform t = QTransform::fromScale(kPx / 0.25, kPx / 0.25);
        {
            QPainter p(&image);
            ArenaScene scene;
            scene.maze = &maze;
            scene.team = team.get();
            scene.layers = ArenaLayer::Robots;
            ArenaPainter::paint(p, t, scene);
        }
        // The disc's colour a little off the pose (the label sits on the centre), none at cell (0,
        // 0).
        const QPoint at = t.map(QPointF(0.60 - 0.05, 0.40)).toPoint();
        QCOMPARE(image.pixelColor(at).rgb(), robotColour(2).rgb());
        QVERIFY(image.pixelColor(t.map(QPointF(0.125, 0.125)).toPoint()).rgb() !=
                robotColour(2).rgb());
        // Heading +y (down the rows): the yellow wedge is below the centre, not above.
        const QColor below = image.pixelColor(t.map(QPointF(0.60, 0.40 + 0.055)).toPoint());
        const QColor above = image.pixelColor(t.map(QPointF(0.60, 0.40 - 0.055)).toPoint());
        QVERIFY2(below.red() > 200 && below.green() > 180 && below.blue() < 120,
                 qPrintable(below.name()));
        QCOMPARE(above.rgb(), robotColour(2).rgb());
    }

    // A calibration point's label (number and residual) is drawn wholly inside the view for points
    // near every edge and corner: the rendered label box (dark, over a white camera image) has its
    // full size and touches no edge.
    void calibrationLabelsStayInsideTheView() {
        ArenaView view;
        view.resize(400, 300);
        view.setMaze(Maze(4, 4, 0.25));
        QImage frame(400, 300, QImage::Format_RGB32);
        frame.fill(Qt::white);
        view.setCameraFrame(frame);
        QFont font = view.font();
        font.setPixelSize(13);
        font.setBold(true);
        const QString label = QStringLiteral("1  123.45 px");
        const int expectedWidth = QFontMetrics(font).horizontalAdvance(label) + 10;
        const QList<QPointF> points{{200, 150}, {2, 2},   {200, 2},   {398, 2},   {2, 150},
                                    {398, 150}, {2, 298}, {200, 298}, {398, 298}, {385, 20}};
        for (const QPointF& at : points) {
            CalibrationOverlay overlay;
            overlay.points = {at};
            overlay.residualsPx = {123.45};
            view.setCalibrationOverlay(overlay);
            QImage image(view.size(), QImage::Format_RGB32);
            view.render(&image);
            int x0 = image.width(), y0 = image.height(), x1 = -1, y1 = -1;
            for (int y = 0; y < image.height(); ++y)
                for (int x = 0; x < image.width(); ++x)
                    if (dark(image.pixel(x, y))) {
                        x0 = std::min(x0, x);
                        x1 = std::max(x1, x);
                        y0 = std::min(y0, y);
                        y1 = std::max(y1, y);
                    }
            const QString where = QStringLiteral("point (%1, %2): label [%3..%4] x [%5..%6]")
                                      .arg(at.x())
                                      .arg(at.y())
                                      .arg(x0)
                                      .arg(x1)
                                      .arg(y0)
                                      .arg(y1);
            QVERIFY2(x1 >= 0, qPrintable(where + " not drawn"));
            QVERIFY2(x1 - x0 + 1 >= expectedWidth - 1,
                     qPrintable(where + QStringLiteral(" narrower than %1").arg(expectedWidth)));
            QVERIFY2(y1 - y0 + 1 >= 17, qPrintable(where + " cut vertically"));
            QVERIFY2(x0 > 0 && y0 > 0 && x1 < image.width() - 1 && y1 < image.height() - 1,
                     qPrintable(where + " touches the edge"));
            const QRectF placed =
                ArenaView::calibrationLabelRect(at, QSizeF(expectedWidth, 18), QRectF(view.rect()));
            QVERIFY2(QRectF(view.rect()).contains(placed), qPrintable(where));
        }
        // Away from the edges the label keeps its place up and to the right of the point.
        QVERIFY(ArenaView::calibrationLabelRect({200, 150}, QSizeF(expectedWidth, 18),
                                                QRectF(view.rect()))
                    .left() > 200);
        QVERIFY(ArenaView::calibrationLabelRect({200, 150}, QSizeF(expectedWidth, 18),
                                                QRectF(view.rect()))
                    .bottom() < 150);
    }

    void cameraModeProjectsTheOverlayThroughTheHomography() {
        // A camera image 640x480 whose ground->image map is a scale of 400 px/m plus an offset:
        // the robot in cell (1, 2) (centre x=0.625 m, y=0.375 m) appears at (100+250, 50+150).
        Maze maze(4, 4, 0.25);
        maze.setGoal({3, 3});
        auto team = std::make_shared<TeamSnapshot>();
        team->maze = maze;
        RobotSnapshot r;
        r.id = 2;
        r.position = {1, 2};
        r.home = {0, 0};
        team->robots.push_back(r);
        Eigen::Matrix3d groundToImage;
        groundToImage << 400, 0, 100, 0, 400, 50, 0, 0, 1;
        ArenaView view;
        view.resize(640, 480);
        view.setMaze(maze);
        view.setTeam(team);
        QImage frame(640, 480, QImage::Format_RGB32);
        frame.fill(QColor(90, 120, 90));
        view.setCameraFrame(frame);
        view.setHomography(PlaneHomography(groundToImage.inverse()));
        QVERIFY(view.cameraMode());
        QVERIFY(!view.groundToDevice().curved());
        const QImage shot = view.grab().toImage();
        QCOMPARE(shot.pixelColor(328, 200).rgb(), robotColour(2).rgb()); // left of its number
        // Outside the maze the camera image shows through.
        QCOMPARE(shot.pixelColor(20, 460).rgb(), QColor(90, 120, 90).rgb());
        const std::optional<Cell> c = view.cellAt(QPointF(350, 200));
        QVERIFY(c.has_value());
        QCOMPARE(*c, (Cell{1, 2}));
    }

    // The simulated camera renders the arena through a k1 = -0.2 lens; the overlay's outer frame
    // must land on the rendered arena's corners, which the homography alone misses by tens of
    // pixels.
    void cameraModeBendsTheOverlayThroughTheLens() {
        Maze maze(8, 14, 0.2); // 8 rows, 14 columns: the arena reaches into the image's corners
        SimulatedCameraOptions options;
        options.width = 640;
        options.height = 360;
        options.noiseSigma = 0;
        options.lightingAmplitude = 0;
        options.gradientAmplitude = 0;
        options.lensK1 = -0.2;
        const SimulatedCamera camera(maze, defaultRobotMarkerConfig(), options);
        QVERIFY(camera.lens().has_value());
        const cv::Mat bgr = camera.render({}, 0);
        const QImage frame =
            QImage(bgr.data, bgr.cols, bgr.rows, int(bgr.step), QImage::Format_BGR888)
                .convertToFormat(QImage::Format_RGB32);

        // The extreme pixels of a set, towards each image corner: top-left, top-right,
        // bottom-right, bottom-left.
        const auto corners = [](const QImage& image, auto&& inSet) {
            std::array<QPointF, 4> best;
            std::array<int, 4> score{INT_MIN, INT_MIN, INT_MIN, INT_MIN};
            for (int y = 0; y < image.height(); ++y)
                for (int x = 0; x < image.width(); ++x) {
                    if (!inSet(x, y)) continue;
                    const std::array<int, 4> s{-x - y, x - y, x + y, -x + y};
                    for (int k = 0; k < 4; ++k)
                        if (s[k] > score[k]) {
                            score[k] = s[k];
                            best[k] = QPointF(x, y);
                        }
                }
            return best;
        };
        const auto differs = [](QRgb a, QRgb b, int by) {
            return std::abs(qRed(a) - qRed(b)) + std::abs(qGreen(a) - qGreen(b)) +
                       std::abs(qBlue(a) - qBlue(b)) >
                   by;
        };
        const QRgb surround = frame.pixel(0, 0);
        const auto rendered =
            corners(frame, [&](int x, int y) { return differs(frame.pixel(x, y), surround, 40); });

        ArenaView view;
        view.resize(640, 360); // the frame at 1:1
        view.setMaze(maze);
        view.setCameraFrame(frame);
        const auto overlayCorners = [&](const CameraGroundMap& map) {
            view.setGroundMap(map);
            view.setLayers(ArenaLayers());
            const QImage plain = view.grab().toImage();
            view.setLayers(ArenaLayer::Grid);
            const QImage shot = view.grab().toImage();
            return corners(shot, [&](int x, int y) {
                return differs(shot.pixel(x, y), plain.pixel(x, y), 30);
            });
        };
        const auto withLens = overlayCorners(camera.groundMap());
        QVERIFY(view.groundToDevice().curved());
        const auto homographyOnly = overlayCorners(CameraGroundMap(camera.homography()));
        for (int k = 0; k < 4; ++k) {
            const double lensError = QLineF(withLens[size_t(k)], rendered[size_t(k)]).length();
            const double plainError =
                QLineF(homographyOnly[size_t(k)], rendered[size_t(k)]).length();
            const QString where = QStringLiteral("corner %1: rendered (%2, %3), overlay (%4, %5), "
                                                 "homography only (%6, %7)")
                                      .arg(k)
                                      .arg(rendered[size_t(k)].x())
                                      .arg(rendered[size_t(k)].y())
                                      .arg(withLens[size_t(k)].x())
                                      .arg(withLens[size_t(k)].y())
                                      .arg(homographyOnly[size_t(k)].x())
                                      .arg(homographyOnly[size_t(k)].y());
            qInfo("%s", qPrintable(where));
            QVERIFY2(lensError <= 3.0, qPrintable(where));
            QVERIFY2(plainError >= 10.0, qPrintable(where));
        }
        // A click on the rendered arena's corner cell finds that cell through the lens.
        view.setGroundMap(camera.groundMap());
        const std::optional<Cell> c = view.cellAt(rendered[0] + QPointF(6, 6));
        QVERIFY(c.has_value());
        QCOMPARE(*c, (Cell{0, 0}));
    }
};

QTEST_MAIN(ArenaPaintingTest)
#include "ArenaPaintingTest.moc"
