// The simulated camera as a frame source: renders the latest robot poses at a set frame rate on its
// own thread.
#pragma once

#include "vision/FrameWorker.h"
#include "vision/SimulatedCamera.h"
#include "vision/ThreadedFrameSource.h"

#include <QTimer>
#include <vector>

namespace coopdyna {

class SimulatedCameraWorker : public FrameWorker {
    Q_OBJECT
public:
    SimulatedCameraWorker(std::shared_ptr<LatestFrameSlot> slot, SimulatedCamera camera);

    void start() override;
    void stop() override;
    void setPoses(const std::vector<GroundPose>& poses) { poses_ = poses; }

private:
    void renderNext();

    SimulatedCamera camera_;
    QTimer timer_;
    std::vector<GroundPose> poses_;
    qint64 index_ = 0;
};

class SimulatedCameraSource : public ThreadedFrameSource {
    Q_OBJECT
public:
    explicit SimulatedCameraSource(SimulatedCamera camera, QObject* parent = nullptr);

    // The poses the next frames show (e.g. from the simulated robots); queued to the camera thread.
    void setPoses(const std::vector<GroundPose>& poses);

private:
    SimulatedCameraSource(const std::shared_ptr<LatestFrameSlot>& slot, SimulatedCamera camera,
                          QObject* parent);
};

} // namespace coopdyna
