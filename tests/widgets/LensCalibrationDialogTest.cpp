// Camera > Calibrate lens: frames grabbed from a (simulated, wide-angle) camera and photos loaded
// from files become views; the running fit recovers the lens; Save writes intrinsics that load.
#include "LensCalibrationDialog.h"

#include "CalibrationSession.h"
#include "grid/Maze.h"
#include "vision/SimulatedCamera.h"

#include <QDoubleSpinBox>
#include <QLabel>
#include <QListWidget>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <cstring>
#include <opencv2/imgproc.hpp>

using namespace coopdyna;

namespace {

QImage toQImage(const cv::Mat& bgr) {
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    return QImage(rgb.data, rgb.cols, rgb.rows, static_cast<qsizetype>(rgb.step),
                  QImage::Format_RGB888)
        .copy();
}

} // namespace

class LensCalibrationDialogTest : public QObject {
    Q_OBJECT

private slots:
    void grabbedChessboardViewsRecoverTheLensAndSave() {
        SimulatedCameraOptions o;
        o.lensK1 = -0.2;
        o.noiseSigma = 3;
        const SimulatedCamera camera(Maze(6, 9, 0.25), defaultRobotMarkerConfig(), o);
        const ChessboardSpec board{9, 6, 0.04};
        const auto poses =
            chessboardCalibrationPoses(board, o.width, o.height, camera.lens()->fx(), 8);
        std::size_t next = 0;
        // The "live camera": the next board pose each time a frame is grabbed, then an empty
        // arena (no board).
        const auto grab = [&] {
            if (next < poses.size()) {
                const auto& p = poses[next++];
                return toQImage(camera.renderChessboard(board, p.first, p.second, 0.1));
            }
            return toQImage(camera.render({}, 0));
        };
        QTemporaryDir dir;
        LensCalibrationDialog dialog(grab, dir.filePath("camera.json"));
        // The dialog's board is in millimetres.
        dialog.findChild<QDoubleSpinBox*>()->setValue(40);
        QCOMPARE(dialog.board().cols, 9);
        int found = 0;
        for (std::size_t i = 0; i < poses.size(); ++i)
            found += dialog.grabView() ? 1 : 0;
        QVERIFY(found >= 6);
        QCOMPARE(dialog.foundViews(), found);
        QVERIFY(!dialog.grabView()); // the arena without a board: listed as skipped
        auto* list = dialog.findChild<QListWidget*>();
        QCOMPARE(list->count(), static_cast<int>(poses.size()) + 1);
        QVERIFY(list->item(list->count() - 1)->text().contains(QStringLiteral("skipped")));
        QVERIFY2(list->item(0)->text().contains(QStringLiteral("rms")),
                 qPrintable(list->item(0)->text()));
        QVERIFY(dialog.calibration().has_value());
        const CameraIntrinsics& c = dialog.calibration()->intrinsics;
        QVERIFY2(std::abs(c.fx() - camera.lens()->fx()) < 0.03 * camera.lens()->fx(),
                 qPrintable(QString::number(c.fx())));
        QVERIFY2(std::abs(c.distCoeffs[0] + 0.2) < 0.04,
                 qPrintable(QString::number(c.distCoeffs[0])));
        QVERIFY(dialog.findChild<QLabel*>(QStringLiteral("lens-rms"))->text().contains("rms"));

        // The undistorted preview straightens the lens: in the first view, re-found there, the
        // middle corner of the board's top row lies on the line through the row's ends to within
        // a pixel; in the bent view it does not.
        const auto bow = [&](const QImage& image) -> double {
            const QImage rgb = image.convertToFormat(QImage::Format_RGB888);
            cv::Mat bgr(rgb.height(), rgb.width(), CV_8UC3);
            for (int y = 0; y < rgb.height(); ++y)
                std::memcpy(bgr.ptr(y), rgb.constScanLine(y),
                            static_cast<std::size_t>(rgb.width() * 3));
            const auto c = findChessboard(bgr, board);
            if (!c) return -1.0;
            const cv::Point2f a = (*c)[0], b = (*c)[8], m = (*c)[4];
            const cv::Point2f d = b - a;
            return std::abs(d.x * (m.y - a.y) - d.y * (m.x - a.x)) / std::hypot(d.x, d.y);
        };
        list->setCurrentRow(0);
        // (the plain preview has the corners drawn in: measure the grabbed frame itself)
        const double bent =
            bow(toQImage(camera.renderChessboard(board, poses[0].first, poses[0].second, 0.1)));
        dialog.setShowUndistorted(true);
        const double straight = bow(dialog.previewImage());
        QVERIFY2(straight >= 0 && straight < 1.0, qPrintable(QString::number(straight)));
        QVERIFY2(bent > straight + 1.0, qPrintable(QString("%1 vs %2").arg(bent).arg(straight)));

        QSignalSpy saved(&dialog, &LensCalibrationDialog::intrinsicsSaved);
        QCOMPARE(dialog.save(dir.filePath("camera.json")), QString());
        QCOMPARE(saved.count(), 1);
        const IntrinsicsLoad load = loadIntrinsicsFile(dir.filePath("camera.json"));
        QVERIFY2(load.intrinsics.has_value(), load.error.c_str());
        QCOMPARE(load.intrinsics->imageWidth, 1280);
        QCOMPARE(dialog.save(dir.filePath("missing/camera.json")).contains("cannot write"), true);
    }

    // Click-to-calibrate with the lens: the residuals of clicks on the bent image are those of the
    // undistorted points (near zero for exact clicks), and the accepted fit keeps the lens.
    void clickCalibrationUndistortsWithTheLens() {
        const Maze maze(6, 9, 0.25);
        SimulatedCameraOptions o;
        o.lensK1 = -0.2;
        const SimulatedCamera camera(maze, defaultRobotMarkerConfig(), o);
        const CameraGroundMap truth = camera.groundMap();
        const auto click = [&](CalibrationSession& s, double x, double y) {
            const Eigen::Vector2d p = *truth.toImage({x, y});
            return s.addClick(QPointF(p.x(), p.y()));
        };
        CalibrationSession plain(maze, 1280, 720), lens(maze, 1280, 720);
        lens.setLens(camera.lens());
        for (CalibrationSession* s : {&plain, &lens}) {
            for (const auto& g : mazeOuterCornersGround(maze))
                QVERIFY(click(*s, g.x(), g.y()));
            QVERIFY(click(*s, 1.0, 0.75)); // grid intersections inside the arena
            QVERIFY(click(*s, 0.25, 1.25));
            QVERIFY(s->fit().has_value());
        }
        QVERIFY2(lens.fit()->rmsPx < 0.05, qPrintable(QString::number(lens.fit()->rmsPx)));
        QVERIFY2(plain.fit()->rmsPx > 1.0, qPrintable(QString::number(plain.fit()->rmsPx)));
        QVERIFY(lens.fit()->camera.has_value());
        QVERIFY(!plain.fit()->camera.has_value());
        QCOMPARE(lens.pairs().back().ground, Eigen::Vector2d(0.25, 1.25));
    }

    void tooFewViewsCannotBeSavedAndMissingImagesAreListed() {
        LensCalibrationDialog dialog({}, QString());
        QVERIFY(!dialog.grabView()); // no camera
        QImage image(640, 480, QImage::Format_RGB888);
        image.fill(Qt::gray);
        QVERIFY(!dialog.addView(image, "grey"));
        QVERIFY(!dialog.calibration());
        QVERIFY(dialog.save("x.json").contains("at least 3 views"));
        dialog.loadImages({QStringLiteral("/nonexistent.png")});
        auto* list = dialog.findChild<QListWidget*>();
        QVERIFY(list->item(list->count() - 1)->text().contains("no image"));
    }
};

QTEST_MAIN(LensCalibrationDialogTest)
#include "LensCalibrationDialogTest.moc"
