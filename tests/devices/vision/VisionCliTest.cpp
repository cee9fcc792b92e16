// The `calibrate` and `track` commands, run as the built coopdyna-cli binary on real files.
#include "files/MazeFile.h"
#include "support/CliProcess.h"
#include "vision/CalibrationFile.h"
#include "vision/CameraIntrinsics.h"
#include "vision/SimulatedCamera.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>
#include <cmath>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

namespace coopdyna {
namespace {

using CliRun = coopdyna::testing::CliResult;
using coopdyna::testing::runCli;

QString write(const QTemporaryDir& dir, const QString& name, const QByteArray& text) {
    const QString path = dir.filePath(name);
    QFile f(path);
    f.open(QIODevice::WriteOnly);
    f.write(text);
    return path;
}

QString lastLine(const QString& text) {
    return text.trimmed().split('\n').last();
}

TEST(CalibrateCommand, PrintsTheMatrixAndEndsWithTheRms) {
    QTemporaryDir dir;
    // Points of a known homography (a pure scale of 2 mm/px plus a shift), one slightly off.
    const QString points = write(dir, "p.txt",
                                 "# u v x y\n"
                                 "100 50 0 0\n"
                                 "1100 50 2 0\n"
                                 "1100 800 2 1.5\n"
                                 "100 800 0 1.5\n"
                                 "600 425 1.001 0.75  # centre, 0.5 px off\n");
    const QString out = dir.filePath("cal.json");
    const CliRun r = runCli({"calibrate", "--points", points, "--out", out});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    EXPECT_TRUE(r.out.contains("H (image -> ground):"));
    const QString last = lastLine(r.out);
    ASSERT_TRUE(last.startsWith("rms_px: ")) << last.toStdString();
    const double rms = last.mid(8).toDouble();
    EXPECT_GT(rms, 0.05); // the off point shows
    EXPECT_LT(rms, 0.5);
    const CalibrationLoad load = loadCalibrationFile(out);
    ASSERT_TRUE(load.calibration) << load.error;
    const auto g = load.calibration->homography.toGround({350, 237.5});
    ASSERT_TRUE(g);
    EXPECT_NEAR(g->x(), 0.5, 0.002);
    EXPECT_NEAR(g->y(), 0.375, 0.002);
    EXPECT_NEAR(load.calibration->rmsPx, rms, 1e-5);
}

TEST(CalibrateCommand, RansacMarksAMisClickAsOutlier) {
    QTemporaryDir dir;
    // 2 mm per pixel exactly, except point 5, clicked 40 px off.
    const QString points = write(dir, "p.txt",
                                 "100 50 0 0\n1100 50 2 0\n1100 800 2 1.5\n100 800 0 1.5\n"
                                 "640 425 1.0 0.75\n350 237.5 0.5 0.375\n850 612.5 1.5 1.125\n");
    const CliRun plain = runCli({"calibrate", "--points", points});
    const CliRun robust =
        runCli({"calibrate", "--points", points, "--ransac", "--ransac-threshold", "2"});
    ASSERT_EQ(plain.exitCode, 0) << plain.err.toStdString();
    ASSERT_EQ(robust.exitCode, 0) << robust.err.toStdString();
    EXPECT_TRUE(robust.out.contains("5: 40.0000 (outlier)")) << robust.out.toStdString();
    EXPECT_FALSE(plain.out.contains("outlier"));
    EXPECT_LT(lastLine(robust.out).mid(8).toDouble(), 1e-3);
    EXPECT_GT(lastLine(plain.out).mid(8).toDouble(), 5.0);
}

TEST(CalibrateCommand, BadInputExitsWithTwoAndNamesTheProblem) {
    QTemporaryDir dir;
    const QString bad = write(dir, "bad.txt", "1 2 3 4\n5 6 seven 8\n");
    CliRun r = runCli({"calibrate", "--points", bad});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains(bad + ":2:5: x (metres): 'seven' is not a number"))
        << r.err.toStdString();

    const QString three = write(dir, "three.txt", "0 0 0 0\n10 0 1 0\n10 10 1 1\n");
    r = runCli({"calibrate", "--points", three});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("need at least 4 point pairs, got 3")) << r.err.toStdString();

    const QString folded =
        write(dir, "folded.txt", "100 100 0 0\n500 110 2 0\n90 390 2 1.5\n520 400 0 1.5\n");
    r = runCli({"calibrate", "--points", folded});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("folds the floor")) << r.err.toStdString();

    r = runCli({"calibrate", "--points", dir.filePath("missing.txt")});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("no such file"));
}

// A short video from the simulated camera, written with a real codec, tracked by the real binary.
TEST(TrackCommand, TracksASimulatedVideoAndWritesTheCsv) {
    QTemporaryDir dir;
    const MazeLoad maze =
        loadMazeFile(QString(COOPDYNA_RESOURCE_DIR) + "/mazes/paper-two-robots.maze");
    ASSERT_TRUE(maze.maze) << maze.error;
    SimulatedCameraOptions options;
    options.width = 640;
    options.height = 360;
    options.noiseSigma = 3;
    const SimulatedCamera camera(*maze.maze, defaultRobotMarkerConfig(), options);
    const QString video = dir.filePath("arena.avi");
    cv::VideoWriter writer(video.toStdString(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                           cv::Size(options.width, options.height));
    ASSERT_TRUE(writer.isOpened());
    const int frames = 12;
    const auto truth = [](int k) {
        return std::vector<GroundPose>{{0.5 + 0.05 * k, 0.6, 0.3},
                                       {1.5, 1.0 - 0.03 * k, -M_PI / 2}};
    };
    for (int k = 0; k < frames; ++k)
        writer.write(camera.render(truth(k), k / 10.0));
    writer.release();

    // The calibration an operator would click: the maze's outer corners, here taken exactly.
    std::vector<PointPair> pairs;
    for (const auto& g : mazeOuterCornersGround(*maze.maze))
        pairs.push_back({*camera.homography().toImage(g), g});
    const QString calibration = dir.filePath("cal.json");
    ASSERT_EQ(
        saveCalibrationFile(fitCalibration(pairs, {}, options.width, options.height), calibration),
        "");

    const QString csv = dir.filePath("poses.csv");
    const QString robots = QString(COOPDYNA_RESOURCE_DIR) + "/robots.json";
    CliRun r = runCli({"track", "--video", video, "--calibration", calibration, "--robots", robots,
                       "--out", csv});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    EXPECT_EQ(lastLine(r.out), QString("frames: %1").arg(frames));
    QFile f(csv);
    ASSERT_TRUE(f.open(QIODevice::ReadOnly));
    const QStringList lines = QString::fromUtf8(f.readAll()).trimmed().split('\n');
    ASSERT_EQ(lines.size(), 1 + 2 * frames);
    EXPECT_EQ(lines[0], "frame,time_s,robot,x_m,y_m,heading_rad,found");
    for (int k = 0; k < frames; ++k)
        for (int i = 0; i < 2; ++i) {
            const QStringList cells = lines[1 + 2 * k + i].split(',');
            ASSERT_EQ(cells.size(), 7);
            EXPECT_EQ(cells[0].toInt(), k);
            EXPECT_NEAR(cells[1].toDouble(), k / 10.0, 1e-3);
            EXPECT_EQ(cells[2].toInt(), i + 1);
            ASSERT_EQ(cells[6], "1") << "frame " << k << " robot " << i + 1;
            const GroundPose t = truth(k)[static_cast<std::size_t>(i)];
            // JPEG compression and a 640x360 image (about 4 mm per pixel) cost some accuracy.
            EXPECT_NEAR(cells[3].toDouble(), t.x, 0.01);
            EXPECT_NEAR(cells[4].toDouble(), t.y, 0.01);
            EXPECT_LT(std::abs(wrapAngle(cells[5].toDouble() - t.heading)), 0.15);
        }

    r = runCli({"track", "--video", video, "--calibration", calibration, "--robots", robots,
                "--max-frames", "5"});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    EXPECT_EQ(lastLine(r.out), "frames: 5");
    EXPECT_TRUE(r.out.startsWith("frame,time_s,robot,x_m,y_m,heading_rad,found\n"));
    EXPECT_EQ(r.out.trimmed().split('\n').size(), 1 + 2 * 5 + 1);
}

QStringList docChessboardPaths() {
    QStringList out;
    for (int i = 1; i <= 14; ++i) {
        const QString path = QString(COOPDYNA_OPENCV_DATA "/left%1.jpg").arg(i, 2, 10, QChar('0'));
        if (QFile::exists(path)) out << path;
    }
    return out;
}

TEST(CalibrateCameraCommand, FitsTheDocPhotosAndNamesTheViewsItSkips) {
    QTemporaryDir dir;
    // A photo of the same camera without the board: named and skipped, not fatal.
    const QString blank = dir.filePath("blank.png");
    ASSERT_TRUE(cv::imwrite(blank.toStdString(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(128))));
    const QStringList photos = docChessboardPaths();
    ASSERT_GE(photos.size(), 10);
    const QString out = dir.filePath("camera.json");
    const CliRun r =
        runCli(QStringList{"calibrate-camera", "--images"} + photos +
               QStringList{blank, "--board", "9x6", "--square", "0.025", "--out", out});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    EXPECT_TRUE(r.out.contains("skipped: " + blank + " (no 9x6 board found)"))
        << r.out.toStdString();
    EXPECT_TRUE(
        r.out.contains(QString("views: %1 of %2 used").arg(photos.size()).arg(photos.size() + 1)))
        << r.out.toStdString();
    const QString last = lastLine(r.out);
    ASSERT_TRUE(last.startsWith("rms_px: ")) << last.toStdString();
    const double rms = last.mid(8).toDouble();
    EXPECT_GT(rms, 0.01);
    EXPECT_LT(rms, 1.0);
    QFile f(out);
    ASSERT_TRUE(f.open(QIODevice::ReadOnly));
    const QJsonObject json = QJsonDocument::fromJson(f.readAll()).object();
    EXPECT_EQ(json["camera_matrix"].toArray().size(), 9);
    EXPECT_EQ(json["dist_coeffs"].toArray().size(), 5);
    EXPECT_EQ(json["image_size"].toArray(), (QJsonArray{640, 480}));
    EXPECT_NEAR(json["rms_px"].toDouble(), rms, 1e-5);
    const IntrinsicsLoad load = loadIntrinsicsFile(out);
    ASSERT_TRUE(load.intrinsics) << load.error;
    EXPECT_GT(load.intrinsics->fx(), 400); // these 640x480 photos: fx about 530 px
    EXPECT_LT(load.intrinsics->fx(), 700);
}

TEST(CalibrateCameraCommand, BadInputExitsWithTwo) {
    QTemporaryDir dir;
    const QStringList photos = docChessboardPaths();
    ASSERT_GE(photos.size(), 2);
    CliRun r = runCli({"calibrate-camera", "--images", photos[0], photos[1], "--board", "9x6",
                       "--square", "0.025"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("need at least 3 views with the whole board, got 2"))
        << r.err.toStdString();
    r = runCli({"calibrate-camera", "--images", photos[0], "--board", "9by6", "--square", "0.025"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("--board: '9by6' is not COLSxROWS")) << r.err.toStdString();
    r = runCli({"calibrate-camera", "--images", dir.filePath("none.jpg"), "--board", "9x6",
                "--square", "0.025"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains(dir.filePath("none.jpg") + ": no such file")) << r.err.toStdString();
    const QString other = dir.filePath("other.png");
    ASSERT_TRUE(cv::imwrite(other.toStdString(), cv::Mat(100, 100, CV_8UC1, cv::Scalar(0))));
    r = runCli(
        {"calibrate-camera", "--images", photos[0], other, "--board", "9x6", "--square", "0.025"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains(other + ": 100x100, but")) << r.err.toStdString();
    r = runCli({"calibrate-camera", "--board", "9x6", "--square", "0.025"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("--images FILE... is required"));
}

// The whole path through a wide-angle lens: a video from the simulated camera with k1 = -0.2, the
// lens file, `calibrate --camera` from clicked points, `track` undistorting the markers.
TEST(TrackCommand, UndistortsMarkersWhenTheCalibrationHasALens) {
    QTemporaryDir dir;
    const Maze maze(6, 9, 0.25);
    SimulatedCameraOptions options;
    options.noiseSigma = 2;
    options.lensK1 = -0.2;
    const SimulatedCamera camera(maze, defaultRobotMarkerConfig(), options);
    const QString video = dir.filePath("lens.avi");
    cv::VideoWriter writer(video.toStdString(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                           cv::Size(options.width, options.height));
    ASSERT_TRUE(writer.isOpened());
    // Near two corners of the arena, where the lens bends most.
    const std::vector<GroundPose> truth{{0.15, 0.15, 0.5}, {2.1, 1.35, -2.0}};
    for (int k = 0; k < 4; ++k)
        writer.write(camera.render(truth, k / 10.0));
    writer.release();

    const QString cameraFile = dir.filePath("camera.json");
    ASSERT_EQ(saveIntrinsicsFile(*camera.lens(), cameraFile), "");
    QByteArray points;
    const double w = 2.25, h = 1.5;
    for (const auto& [x, y] : std::vector<std::pair<double, double>>{
             {0, 0}, {w, 0}, {w, h}, {0, h}, {w / 2, 0}, {w / 2, h}}) {
        const Eigen::Vector2d p = *camera.groundMap().toImage({x, y});
        points += QByteArray::number(p.x(), 'f', 3) + " " + QByteArray::number(p.y(), 'f', 3) +
                  " " + QByteArray::number(x) + " " + QByteArray::number(y) + "\n";
    }
    const QString pointsFile = write(dir, "points.txt", points);
    const QString withLens = dir.filePath("cal-lens.json"), plain = dir.filePath("cal.json");
    CliRun r =
        runCli({"calibrate", "--points", pointsFile, "--camera", cameraFile, "--out", withLens});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    EXPECT_LT(lastLine(r.out).mid(8).toDouble(), 0.05);
    EXPECT_TRUE(r.out.contains("points undistorted before the fit"));
    r = runCli({"calibrate", "--points", pointsFile, "--out", plain});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    EXPECT_GT(lastLine(r.out).mid(8).toDouble(), 2.0); // a homography cannot bend the lines
    const CalibrationLoad stored = loadCalibrationFile(withLens);
    ASSERT_TRUE(stored.calibration) << stored.error;
    ASSERT_TRUE(stored.calibration->camera);
    EXPECT_EQ(stored.calibration->imageWidth, 1280); // taken from the camera file

    const QString robots = QString(COOPDYNA_RESOURCE_DIR) + "/robots.json";
    const auto worst = [&](const QString& calibration) {
        const CliRun t =
            runCli({"track", "--video", video, "--calibration", calibration, "--robots", robots});
        EXPECT_EQ(t.exitCode, 0) << t.err.toStdString();
        double e = 0;
        const QStringList lines = t.out.trimmed().split('\n');
        for (qsizetype i = 1; i + 1 < lines.size(); ++i) {
            const QStringList cells = lines[i].split(',');
            if (cells.size() != 7 || cells[6] != "1") return 1e9;
            const GroundPose g = truth[static_cast<std::size_t>(cells[2].toInt() - 1)];
            e = std::max(e, std::hypot(cells[3].toDouble() - g.x, cells[4].toDouble() - g.y));
        }
        return e;
    };
    EXPECT_LT(worst(withLens), 0.006);
    EXPECT_GT(worst(plain), 0.015);

    r = runCli(
        {"calibrate", "--points", pointsFile, "--camera", cameraFile, "--image-size", "640x480"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("differs from")) << r.err.toStdString();
    const QString badCamera = write(dir, "bad-camera.json", R"({"camera_matrix":[1,2]})");
    r = runCli({"calibrate", "--points", pointsFile, "--camera", badCamera});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains(badCamera + ": camera_matrix must have 9 elements, not 2"))
        << r.err.toStdString();
}

TEST(TrackCommand, TracksArucoRobotsWithTheSameCsv) {
    QTemporaryDir dir;
    const Maze maze(6, 9, 0.25);
    const QString robots = write(dir, "robots.json", R"({
        "marker": {"aruco_dictionary": "DICT_4X4_50", "aruco_side_m": 0.09},
        "robots": [{"id": 1, "name": "a", "aruco_id": 5}, {"id": 2, "name": "b", "aruco_id": 9}]})");
    const RobotConfigLoad markers = loadRobotMarkerConfig(robots);
    ASSERT_TRUE(markers.config) << markers.error;
    SimulatedCameraOptions options;
    options.noiseSigma = 2;
    const SimulatedCamera camera(maze, *markers.config, options);
    const QString video = dir.filePath("aruco.avi");
    cv::VideoWriter writer(video.toStdString(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                           cv::Size(options.width, options.height));
    ASSERT_TRUE(writer.isOpened());
    const std::vector<GroundPose> truth{{0.6, 0.5, 0.4}, {1.7, 1.1, 2.5}};
    for (int k = 0; k < 3; ++k)
        writer.write(camera.render(truth, k / 10.0));
    writer.release();
    std::vector<PointPair> pairs;
    for (const auto& g : mazeOuterCornersGround(maze))
        pairs.push_back({*camera.homography().toImage(g), g});
    const QString calibration = dir.filePath("cal.json");
    ASSERT_EQ(saveCalibrationFile(fitCalibration(pairs, {}, 1280, 720), calibration), "");
    const CliRun r =
        runCli({"track", "--video", video, "--calibration", calibration, "--robots", robots});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QStringList lines = r.out.trimmed().split('\n');
    ASSERT_EQ(lines.size(), 1 + 2 * 3 + 1);
    EXPECT_EQ(lines[0], "frame,time_s,robot,x_m,y_m,heading_rad,found");
    for (int i = 1; i <= 6; ++i) {
        const QStringList cells = lines[i].split(',');
        ASSERT_EQ(cells.size(), 7);
        ASSERT_EQ(cells[6], "1") << lines[i].toStdString();
        const GroundPose g = truth[static_cast<std::size_t>(cells[2].toInt() - 1)];
        EXPECT_NEAR(cells[3].toDouble(), g.x, 0.005);
        EXPECT_NEAR(cells[4].toDouble(), g.y, 0.005);
        EXPECT_LT(std::abs(wrapAngle(cells[5].toDouble() - g.heading)), 0.05);
    }
    const QString bad = write(dir, "bad.json", R"({"marker": {"aruco_dictionary": "DICT_4X4_50",
        "aruco_side_m": 0.09}, "robots": [{"id": 1, "name": "a"}]})");
    const CliRun b =
        runCli({"track", "--video", video, "--calibration", calibration, "--robots", bad});
    EXPECT_EQ(b.exitCode, 2);
    EXPECT_TRUE(b.err.contains(bad + ": robots[0].aruco_id is missing")) << b.err.toStdString();
}

TEST(TrackCommand, BadInputExitsWithTwo) {
    QTemporaryDir dir;
    const QString robots = QString(COOPDYNA_RESOURCE_DIR) + "/robots.json";
    const QString badCal = write(dir, "cal.json", "{\"H\": 3}");
    CliRun r = runCli({"track", "--video", "x.avi", "--calibration", badCal, "--robots", robots});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains(badCal)) << r.err.toStdString();
    r = runCli({"track", "--video", "x.avi", "--robots", robots});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("--calibration is required"));
}

} // namespace
} // namespace coopdyna
