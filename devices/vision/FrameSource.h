// The camera as the tracker and the UI see it: a QObject that delivers the newest frame, real or simulated.
#pragma once

#include <QMetaType>
#include <QObject>
#include <QString>

#include <opencv2/core.hpp>

#include <mutex>
#include <optional>

namespace coopdyna {

struct VideoFrame {
    cv::Mat image;      // BGR, CV_8UC3; never written again once published (each frame is fresh)
    double timeS = 0;   // the source's clock: file time, simulated time, or seconds since connect
    qint64 index = 0;   // frame number since start (gaps mean dropped frames)
};

// A two-sided hand-over of the newest frame between the capture thread and the consumer: the
// producer overwrites an untaken frame (stale frames are dropped, never queued).
class LatestFrameSlot {
public:
    // Returns true if the slot was empty, i.e. the consumer must be told that a frame is waiting.
    bool put(VideoFrame frame) {
        const std::lock_guard lock(mutex_);
        const bool wasEmpty = !frame_.has_value();
        if (!wasEmpty) ++dropped_;
        frame_ = std::move(frame);
        return wasEmpty;
    }
    std::optional<VideoFrame> take() {
        const std::lock_guard lock(mutex_);
        std::optional<VideoFrame> out = std::move(frame_);
        frame_.reset();
        return out;
    }
    bool pending() const {
        const std::lock_guard lock(mutex_);
        return frame_.has_value();
    }
    qint64 dropped() const {
        const std::lock_guard lock(mutex_);
        return dropped_;
    }

private:
    mutable std::mutex mutex_;
    std::optional<VideoFrame> frame_;
    qint64 dropped_ = 0;
};

class FrameSource : public QObject {
    Q_OBJECT
public:
    using QObject::QObject;

    // Both return at once; the work happens on the source's own thread.
    virtual void start() = 0;
    virtual void stop() = 0;
    virtual qint64 droppedFrames() const = 0;

signals:
    void frameReady(const coopdyna::VideoFrame& frame);
    void fpsMeasured(double fps);
    void error(const QString& message); // once per cause and connection, never per frame
    void endOfStream();
};

} // namespace coopdyna

Q_DECLARE_METATYPE(coopdyna::VideoFrame)
