#include "vision/VideoCaptureSource.h"

#include <QLoggingCategory>

namespace coopdyna {

Q_LOGGING_CATEGORY(lcCapture, "coopdyna.vision.capture")

VideoCaptureWorker::VideoCaptureWorker(std::shared_ptr<LatestFrameSlot> slot,
                                       CaptureSettings settings)
    : FrameWorker(std::move(slot)), settings_(std::move(settings)), readTimer_(this),
      reopenTimer_(this), backoffMs_(settings_.reopenInitialMs) {
    readTimer_.setTimerType(Qt::PreciseTimer);
    reopenTimer_.setSingleShot(true);
    connect(&readTimer_, &QTimer::timeout, this, &VideoCaptureWorker::readNext);
    connect(&reopenTimer_, &QTimer::timeout, this, [this] {
        if (running_ && open()) readTimer_.start();
    });
}

void VideoCaptureWorker::start() {
    if (running_) return;
    running_ = true;
    index_ = 0;
    backoffMs_ = settings_.reopenInitialMs;
    errorReported_ = false;
    if (open()) readTimer_.start();
}

void VideoCaptureWorker::stop() {
    running_ = false;
    readTimer_.stop();
    reopenTimer_.stop();
    capture_.release();
}

void VideoCaptureWorker::reportOnce(const std::string& message) {
    if (errorReported_) return;
    errorReported_ = true;
    qCWarning(lcCapture, "%s", message.c_str());
    emit error(QString::fromStdString(message));
}

bool VideoCaptureWorker::open() {
    const VideoSourceSpec& s = settings_.source;
    if (!openVideoSource(s, capture_) || !capture_.isOpened()) {
        capture_.release();
        if (!s.isLive()) {
            reportOnce(s.describe() + ": cannot open the video");
            running_ = false;
            return false;
        }
        connectionLost("cannot open " + s.describe());
        return false;
    }
    qCInfo(lcCapture, "opened %s", s.describe().c_str());
    connectedAt_ = std::chrono::steady_clock::now();
    fileFps_ = s.isLive() ? 0 : capture_.get(cv::CAP_PROP_FPS);
    // Live sources block in read() until the next frame: poll with no delay. Files are either
    // paced at their own rate or read whenever the consumer has taken the previous frame.
    const bool paced = !s.isLive() && settings_.realTimeFiles && fileFps_ > 0;
    readTimer_.setInterval(paced ? static_cast<int>(std::lround(1000.0 / fileFps_)) : 0);
    resetFps();
    return true;
}

void VideoCaptureWorker::connectionLost(const std::string& why) {
    capture_.release();
    readTimer_.stop();
    reportOnce(why);
    qCInfo(lcCapture, "retrying %s in %d ms", settings_.source.describe().c_str(), backoffMs_);
    emit reopenScheduled(backoffMs_);
    reopenTimer_.start(backoffMs_);
    backoffMs_ = std::min(backoffMs_ * 2, settings_.reopenMaxMs);
}

void VideoCaptureWorker::frameTaken() {
    if (running_ && capture_.isOpened() && !readTimer_.isActive() && !reopenTimer_.isActive())
        readTimer_.start();
}

void VideoCaptureWorker::readNext() {
    if (!running_ || !capture_.isOpened()) return;
    const bool everyFrame = !settings_.source.isLive() && !settings_.realTimeFiles;
    if (everyFrame && framePending()) {
        readTimer_.stop(); // resumed by frameTaken(): a file is never read ahead of its consumer
        return;
    }
    VideoFrame
        frame; // a fresh buffer each time: the previous one may still be in the consumer's hands
    const double positionMs = capture_.get(cv::CAP_PROP_POS_MSEC);
    if (!capture_.read(frame.image) || frame.image.empty()) {
        if (settings_.source.isLive()) {
            connectionLost(settings_.source.describe() + ": the stream stopped");
            return;
        }
        if (settings_.loop && index_ > 0 && capture_.set(cv::CAP_PROP_POS_FRAMES, 0)) return;
        readTimer_.stop();
        running_ = false;
        flushFps();
        qCInfo(lcCapture, "end of %s after %lld frames", settings_.source.describe().c_str(),
               static_cast<long long>(index_));
        emit endOfStream();
        return;
    }
    frame.capturedNs = std::chrono::duration_cast<std::chrono::nanoseconds>(
                           std::chrono::steady_clock::now().time_since_epoch())
                           .count();
    if (settings_.source.isLive()) {
        errorReported_ = false; // frames flow: the next failure is news again
        backoffMs_ = settings_.reopenInitialMs;
        frame.timeS =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - connectedAt_).count();
    } else {
        frame.timeS = fileFps_ > 0 ? static_cast<double>(index_) / fileFps_ : positionMs / 1000.0;
    }
    frame.index = index_++;
    publish(std::move(frame));
    if (everyFrame && framePending()) readTimer_.stop();
}

VideoCaptureSource::VideoCaptureSource(CaptureSettings settings, QObject* parent)
    : VideoCaptureSource(std::make_shared<LatestFrameSlot>(), std::move(settings), parent) {}

VideoCaptureSource::VideoCaptureSource(const std::shared_ptr<LatestFrameSlot>& slot,
                                       CaptureSettings settings, QObject* parent)
    : ThreadedFrameSource(slot, std::make_unique<VideoCaptureWorker>(slot, std::move(settings)),
                          "capture", parent) {
    connect(static_cast<VideoCaptureWorker*>(worker()), &VideoCaptureWorker::reopenScheduled, this,
            &VideoCaptureSource::reopenScheduled, Qt::QueuedConnection);
}

} // namespace coopdyna
