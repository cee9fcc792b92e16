#include "rig/MjpegServer.h"

#include <QTest>
#include <QTimer>
#include <atomic>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <thread>

using namespace coopdyna::rig;

// The real consumer: cv::VideoCapture on its own thread reads the stream the server publishes.
TEST(MjpegServer, VideoCaptureReadsTheNewestFrames) {
    MjpegServer server;
    ASSERT_TRUE(server.listen(0)) << server.errorString().toStdString();
    std::atomic<int> frameNumber{0};
    QTimer timer;
    QObject::connect(&timer, &QTimer::timeout, &server, [&] {
        // A 320x240 frame whose green level tells which frame it is.
        const int n = ++frameNumber;
        cv::Mat frame(240, 320, CV_8UC3, cv::Scalar(20, (n * 10) % 250, 200));
        cv::rectangle(frame, {40, 40, 60, 60}, cv::Scalar(255, 255, 255), cv::FILLED);
        server.publish(frame);
    });
    timer.start(30);

    std::atomic<bool> done{false};
    std::atomic<int> read{0};
    cv::Size size;
    cv::Scalar corner;
    std::thread reader([&] {
        cv::VideoCapture capture(
            "http://127.0.0.1:" + std::to_string(server.port()) + "/stream.mjpg", cv::CAP_FFMPEG);
        cv::Mat frame;
        for (int i = 0; capture.isOpened() && i < 5 && capture.read(frame); ++i) {
            size = frame.size();
            corner = cv::mean(frame(cv::Rect(200, 150, 40, 40)));
            read = i + 1;
        }
        done = true;
    });
    const bool finished = QTest::qWaitFor([&] { return done.load(); }, 15000);
    timer.stop();
    if (!finished) { // unblock the reader: closing the server ends the stream
        server.deleteLater();
        QTest::qWait(100);
    }
    reader.join();
    ASSERT_TRUE(finished);
    ASSERT_EQ(read.load(), 5);
    EXPECT_EQ(size, cv::Size(320, 240));
    EXPECT_NEAR(corner[0], 20, 8);  // blue
    EXPECT_NEAR(corner[2], 200, 8); // red
}
