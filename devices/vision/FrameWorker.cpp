#include "vision/FrameWorker.h"

namespace coopdyna {

void FrameWorker::publish(VideoFrame frame) {
    if (!fpsClock_.isValid()) fpsClock_.start();
    ++fpsFrames_;
    if (fpsClock_.elapsed() >= 1000) flushFps();
    if (slot_->put(std::move(frame))) emit frameAvailable();
}

void FrameWorker::flushFps() {
    if (!fpsClock_.isValid() || fpsFrames_ == 0) return;
    const qint64 ns = fpsClock_.nsecsElapsed();
    if (ns > 0) emit fpsMeasured(fpsFrames_ * 1e9 / static_cast<double>(ns));
    fpsFrames_ = 0;
    fpsClock_.restart();
}

} // namespace coopdyna
