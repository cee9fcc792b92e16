// The `calibrate` and `track` commands, run as the built coopdyna-cli binary on real files.
#include "files/MazeFile.h"
#include "support/CliProcess.h"
#include "vision/CalibrationFile.h"
#include "vision/SimulatedCamera.h"

#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <cmath>
#include <gtest/gtest.h>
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
