// Capture on real threads: a real video file through cv::VideoCapture, the simulated camera as a
// live source with a slow consumer (stale frames dropped), and failing sources reported once.
#include "files/MazeFile.h"
#include "vision/MarkerTracker.h"
#include "vision/SimulatedCameraSource.h"
#include "vision/VideoCaptureSource.h"

#include <QEventLoop>
#include <QSignalSpy>
#include <QTest>
#include <QThread>
#include <QTimer>
#include <gtest/gtest.h>

namespace coopdyna {
namespace {

const std::string kVtest = std::string(COOPDYNA_OPENCV_DATA) + "/vtest.avi";

TEST(VideoCaptureSource, ReadsEveryFrameOfAFileOnItsThreadAndReportsFps) {
    cv::VideoCapture reference(kVtest);
    ASSERT_TRUE(reference.isOpened());
    const auto expected = static_cast<qint64>(reference.get(cv::CAP_PROP_FRAME_COUNT));
    const double fileFps = reference.get(cv::CAP_PROP_FPS);
    ASSERT_GT(expected, 100);

    CaptureSettings settings;
    settings.source = parseVideoSource(QString::fromStdString(kVtest));
    VideoCaptureSource source(settings);
    QSignalSpy ends(&source, &FrameSource::endOfStream);
    QSignalSpy fps(&source, &FrameSource::fpsMeasured);
    QSignalSpy errors(&source, &FrameSource::error);
    std::vector<qint64> indices;
    std::vector<double> times;
    Qt::HANDLE consumerThread = nullptr;
    cv::Size size;
    QObject::connect(&source, &FrameSource::frameReady, &source, [&](const VideoFrame& f) {
        indices.push_back(f.index);
        times.push_back(f.timeS);
        consumerThread = QThread::currentThreadId();
        size = f.image.size();
    });
    source.start();
    ASSERT_TRUE(ends.wait(60000)) << "no end of stream; frames so far: " << indices.size();
    EXPECT_EQ(static_cast<qint64>(indices.size()), expected); // every frame, none dropped
    for (std::size_t i = 0; i < indices.size(); ++i) {
        ASSERT_EQ(indices[i], static_cast<qint64>(i));
        EXPECT_NEAR(times[i], static_cast<double>(i) / fileFps, 1e-9);
    }
    EXPECT_EQ(consumerThread, QThread::currentThreadId()); // delivered on the owner's thread
    EXPECT_EQ(size, cv::Size(768, 576));
    EXPECT_EQ(source.droppedFrames(), 0);
    ASSERT_GE(fps.count(), 1);
    for (const auto& args : fps)
        EXPECT_GT(args.at(0).toDouble(), 0.0);
    EXPECT_EQ(errors.count(), 0);
    EXPECT_EQ(ends.count(), 1);
}

TEST(VideoCaptureSource, RealTimePlaybackRunsAtTheFilesRateAndMeasuresIt) {
    cv::VideoCapture reference(kVtest);
    const double fileFps = reference.get(cv::CAP_PROP_FPS);
    ASSERT_GT(fileFps, 0);
    CaptureSettings settings;
    settings.source = parseVideoSource(QString::fromStdString(kVtest));
    settings.realTimeFiles = true;
    VideoCaptureSource source(settings);
    QSignalSpy fps(&source, &FrameSource::fpsMeasured);
    QSignalSpy frames(&source, &FrameSource::frameReady);
    source.start();
    ASSERT_TRUE(fps.wait(5000));
    source.stop();
    // About one second of playback: the measured rate is the file's, not the disk's.
    EXPECT_NEAR(fps.at(0).at(0).toDouble(), fileFps, 0.25 * fileFps);
    EXPECT_NEAR(static_cast<double>(frames.count()), fileFps, 0.5 * fileFps);
}

TEST(VideoCaptureSource, LoopingAFileNeverEndsTheStream) {
    cv::VideoCapture reference(kVtest);
    const auto onePass = static_cast<qint64>(reference.get(cv::CAP_PROP_FRAME_COUNT));
    CaptureSettings settings;
    settings.source = parseVideoSource(QString::fromStdString(kVtest));
    settings.loop = true;
    VideoCaptureSource source(settings);
    QSignalSpy ends(&source, &FrameSource::endOfStream);
    qint64 last = -1;
    bool increasing = true;
    QEventLoop loop; // not QTest::qWait: it sleeps 10 ms per round and would pace the file
    QObject::connect(&source, &FrameSource::frameReady, &source, [&](const VideoFrame& f) {
        increasing = increasing && f.index == last + 1;
        last = f.index;
        if (last > onePass + 20) loop.quit();
    });
    QTimer::singleShot(180000, &loop, &QEventLoop::quit); // generous for sanitizer builds
    source.start();
    loop.exec();
    source.stop();
    EXPECT_GT(last, onePass + 20); // into the second pass
    EXPECT_TRUE(increasing);
    EXPECT_EQ(ends.count(), 0);
}

TEST(VideoCaptureSource, AMissingFileIsReportedOnce) {
    CaptureSettings settings;
    settings.source = parseVideoSource("/nonexistent/arena.avi");
    VideoCaptureSource source(settings);
    QSignalSpy errors(&source, &FrameSource::error);
    QSignalSpy frames(&source, &FrameSource::frameReady);
    source.start();
    ASSERT_TRUE(errors.wait(10000));
    QTest::qWait(300);
    EXPECT_EQ(errors.count(), 1);
    EXPECT_TRUE(errors.at(0).at(0).toString().contains("/nonexistent/arena.avi"))
        << errors.at(0).at(0).toString().toStdString();
    EXPECT_EQ(frames.count(), 0);
}

TEST(VideoCaptureSource, ADeadLiveSourceIsRetriedWithBackoffAndReportedOnce) {
    CaptureSettings settings;
    settings.source = parseVideoSource("http://127.0.0.1:9/arena.mjpg"); // discard port: refused
    settings.reopenInitialMs = 50;
    settings.reopenMaxMs = 400;
    VideoCaptureSource source(settings);
    QSignalSpy errors(&source, &FrameSource::error);
    QSignalSpy reopen(&source, &VideoCaptureSource::reopenScheduled);
    source.start();
    for (int i = 0; i < 300 && reopen.count() < 4; ++i)
        reopen.wait(200); // a sanitizer build opens slowly
    ASSERT_GE(reopen.count(), 4);
    EXPECT_EQ(errors.count(), 1); // one report for the whole outage
    EXPECT_EQ(reopen.at(0).at(0).toInt(), 50);
    EXPECT_EQ(reopen.at(1).at(0).toInt(), 100);
    EXPECT_EQ(reopen.at(2).at(0).toInt(), 200);
    EXPECT_EQ(reopen.at(3).at(0).toInt(), 400);
}

TEST(SimulatedCameraSource, DeliversOnlyTheNewestFrameToASlowConsumer) {
    const MazeLoad maze =
        loadMazeFile(QString(COOPDYNA_RESOURCE_DIR) + "/mazes/paper-two-robots.maze");
    ASSERT_TRUE(maze.maze);
    SimulatedCameraOptions options;
    options.width = 320;
    options.height = 240;
    options.frameRate = 100;
    SimulatedCameraSource source(SimulatedCamera(*maze.maze, defaultRobotMarkerConfig(), options));
    source.setPoses({{1.0, 0.75, 0.0}});
    std::vector<qint64> indices;
    QSignalSpy fps(&source, &FrameSource::fpsMeasured);
    QObject::connect(&source, &FrameSource::frameReady, &source, [&](const VideoFrame& f) {
        indices.push_back(f.index);
        EXPECT_NEAR(f.timeS, f.index / 100.0, 1e-12);
        QThread::msleep(40); // a consumer four times slower than the camera
    });
    source.start();
    QTest::qWait(1500);
    source.stop();
    ASSERT_GE(indices.size(), 5u);
    for (std::size_t i = 1; i < indices.size(); ++i)
        EXPECT_GT(indices[i], indices[i - 1]);
    // Frames arrive about every 40 ms while the camera makes one every 10 ms: most were dropped,
    // none was queued (a queue would deliver consecutive indices, late).
    const qint64 span = indices.back() - indices.front();
    EXPECT_GT(span, static_cast<qint64>(2 * indices.size()));
    EXPECT_GT(source.droppedFrames(), 0);
    ASSERT_GE(fps.count(), 1);
    EXPECT_GT(fps.at(0).at(0).toDouble(), 30.0);
}

// The tracker behind the frame-source interface: the simulated camera shows the poses it is given,
// and new poses show up in later frames.
TEST(SimulatedCameraSource, FeedsTheTrackerThePosesItIsGiven) {
    const MazeLoad maze =
        loadMazeFile(QString(COOPDYNA_RESOURCE_DIR) + "/mazes/paper-two-robots.maze");
    ASSERT_TRUE(maze.maze);
    SimulatedCameraOptions options;
    options.frameRate = 30;
    SimulatedCamera camera(*maze.maze, defaultRobotMarkerConfig(), options);
    MarkerTracker tracker(camera.markers(), camera.homography());
    SimulatedCameraSource source(std::move(camera));
    const std::vector<GroundPose> first{{0.6, 0.4, 0.0}, {1.4, 1.1, M_PI / 2}};
    const std::vector<GroundPose> second{{0.9, 0.6, -1.0}, {1.1, 1.3, 2.0}};
    source.setPoses(first);
    int seenFirst = 0, seenSecond = 0, other = 0;
    QEventLoop loop;
    const auto near = [](const RobotObservation& o, const GroundPose& p) {
        return o.found && std::hypot(o.pose.x - p.x, o.pose.y - p.y) < 0.005 &&
               std::abs(wrapAngle(o.pose.heading - p.heading)) < 0.05;
    };
    QObject::connect(&source, &FrameSource::frameReady, &source, [&](const VideoFrame& f) {
        const auto seen = tracker.track(f.image, f.timeS);
        if (near(seen[0], first[0]) && near(seen[1], first[1])) {
            if (++seenFirst == 3) source.setPoses(second);
        } else if (near(seen[0], second[0]) && near(seen[1], second[1])) {
            if (++seenSecond == 3) loop.quit();
        } else {
            ++other;
        }
    });
    QTimer::singleShot(60000, &loop, &QEventLoop::quit);
    source.start();
    loop.exec();
    source.stop();
    EXPECT_GE(seenFirst, 3);
    EXPECT_EQ(seenSecond, 3);
    EXPECT_LE(other, 2); // at most a frame or two rendered while the new poses were on their way
}

} // namespace
} // namespace coopdyna
