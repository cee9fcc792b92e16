// The camera as the tracker and the UI see it: a QObject that delivers the newest frame, real or
// simulated.
#pragma once

#include <QMetaType>
#include <QObject>
#include <QString>
#include <opencv2/core.hpp>

namespace coopdyna {

// One captured frame and where it sits in its stream.
struct VideoFrame {
    cv::Mat image;    // BGR, CV_8UC3; never written again once published (each frame is fresh)
    double timeS = 0; // the source's clock: file time, simulated time, or seconds since connect
    qint64 index = 0; // frame number since start (gaps mean dropped frames)
    // Steady-clock nanoseconds when the capture had the frame (0: not known). The start of the
    // control loop's latency (docs/performance-rig.md).
    qint64 capturedNs = 0;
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
