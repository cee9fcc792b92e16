// Frames from a real cv::VideoCapture (camera index, file or URL) read on their own QThread.
#pragma once

#include "vision/FrameWorker.h"
#include "vision/ThreadedFrameSource.h"
#include "vision/VideoSource.h"

#include <QTimer>
#include <chrono>

namespace coopdyna {

struct CaptureSettings {
    VideoSourceSpec source;
    // Files: deliver every frame as fast as the consumer takes it (analysis), or play at the
    // file's own frame rate dropping what the consumer cannot keep up with (live-like display).
    bool realTimeFiles = false;
    bool loop = false;         // files: start again at the end instead of ending the stream
    int reopenInitialMs = 250; // live sources: first retry after a drop or failed open ...
    int reopenMaxMs = 8000;    // ... doubling up to this
};

class VideoCaptureWorker : public FrameWorker {
    Q_OBJECT
public:
    VideoCaptureWorker(std::shared_ptr<LatestFrameSlot> slot, CaptureSettings settings);

    void start() override;
    void stop() override;
    void frameTaken() override;

signals:
    void reopenScheduled(int delayMs);

private:
    bool open();
    void readNext();
    void connectionLost(const std::string& why);
    void reportOnce(const std::string& message);

    CaptureSettings settings_;
    cv::VideoCapture capture_;
    QTimer readTimer_;
    QTimer reopenTimer_;
    int backoffMs_;
    bool running_ = false;
    bool errorReported_ = false; // per connection: reset when frames flow again
    double fileFps_ = 0;
    qint64 index_ = 0;
    std::chrono::steady_clock::time_point connectedAt_;
};

class VideoCaptureSource : public ThreadedFrameSource {
    Q_OBJECT
public:
    explicit VideoCaptureSource(CaptureSettings settings, QObject* parent = nullptr);

signals:
    void reopenScheduled(int delayMs);

private:
    VideoCaptureSource(const std::shared_ptr<LatestFrameSlot>& slot, CaptureSettings settings,
                       QObject* parent);
};

} // namespace coopdyna
