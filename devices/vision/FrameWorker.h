// The part of a frame source that lives on the capture thread: produces frames into a
// LatestFrameSlot.
#pragma once

#include "vision/LatestFrameSlot.h"

#include <QElapsedTimer>
#include <QObject>
#include <memory>

namespace coopdyna {

class FrameWorker : public QObject {
    Q_OBJECT
public:
    explicit FrameWorker(std::shared_ptr<LatestFrameSlot> slot) : slot_(std::move(slot)) {}

    virtual void start() = 0;
    virtual void stop() = 0;
    // The consumer took the frame: a source that must not drop (a file read frame by frame) goes
    // on.
    virtual void frameTaken() {}

signals:
    void frameAvailable();
    void fpsMeasured(double fps);
    void error(const QString& message);
    void endOfStream();

protected:
    // Hands `frame` over and keeps the frame-rate count (reported about once a second).
    void publish(VideoFrame frame);
    // Reports the rate over the frames since the last report (at the end of a stream).
    void flushFps();
    void resetFps() {
        fpsFrames_ = 0;
        fpsClock_.invalidate();
    }
    bool framePending() const { return slot_->pending(); }

private:
    std::shared_ptr<LatestFrameSlot> slot_;
    QElapsedTimer fpsClock_;
    int fpsFrames_ = 0;
};

} // namespace coopdyna
