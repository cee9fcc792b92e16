#include "vision/SimulatedCameraSource.h"

#include <cmath>

namespace coopdyna {

SimulatedCameraWorker::SimulatedCameraWorker(std::shared_ptr<LatestFrameSlot> slot,
                                             SimulatedCamera camera)
    : FrameWorker(std::move(slot)), camera_(std::move(camera)), timer_(this) {
    timer_.setTimerType(Qt::PreciseTimer);
    timer_.setInterval(
        std::max(1, static_cast<int>(std::lround(1000.0 / camera_.options().frameRate))));
    connect(&timer_, &QTimer::timeout, this, &SimulatedCameraWorker::renderNext);
}

void SimulatedCameraWorker::start() {
    if (timer_.isActive()) return;
    resetFps();
    timer_.start();
}

void SimulatedCameraWorker::stop() {
    timer_.stop();
    flushFps();
}

void SimulatedCameraWorker::renderNext() {
    // Simulated time is the frame number over the frame rate: the same run renders the same frames
    // whatever the machine's load (a late tick shows the next frame, it does not skip time).
    VideoFrame frame;
    frame.index = index_++;
    frame.timeS = static_cast<double>(frame.index) / camera_.options().frameRate;
    frame.image = camera_.render(poses_, frame.timeS);
    publish(std::move(frame));
}

SimulatedCameraSource::SimulatedCameraSource(SimulatedCamera camera, QObject* parent)
    : SimulatedCameraSource(std::make_shared<LatestFrameSlot>(), std::move(camera), parent) {}

SimulatedCameraSource::SimulatedCameraSource(const std::shared_ptr<LatestFrameSlot>& slot,
                                             SimulatedCamera camera, QObject* parent)
    : ThreadedFrameSource(slot, std::make_unique<SimulatedCameraWorker>(slot, std::move(camera)),
                          "simulated-camera", parent) {}

void SimulatedCameraSource::setPoses(const std::vector<GroundPose>& poses) {
    auto* camera = static_cast<SimulatedCameraWorker*>(worker());
    QMetaObject::invokeMethod(
        camera, [camera, poses] { camera->setPoses(poses); }, Qt::QueuedConnection);
}

} // namespace coopdyna
