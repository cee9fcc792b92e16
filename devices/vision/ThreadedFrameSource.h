// A FrameSource whose FrameWorker runs on its own QThread; signals arrive on the owner's thread.
#pragma once

#include "vision/FrameSource.h"
#include "vision/FrameWorker.h"
#include "vision/LatestFrameSlot.h"

#include <QThread>
#include <memory>

namespace coopdyna {

// Owns a FrameWorker on its own QThread and forwards its signals on the owner's thread.
class ThreadedFrameSource : public FrameSource {
    Q_OBJECT
public:
    ~ThreadedFrameSource() override;

    void start() override;
    void stop() override;
    qint64 droppedFrames() const override { return slot_->dropped(); }

protected:
    // `worker` writes into `slot`; it is moved to this source's thread.
    ThreadedFrameSource(std::shared_ptr<LatestFrameSlot> slot, std::unique_ptr<FrameWorker> worker,
                        const QString& threadName, QObject* parent);
    FrameWorker* worker() const { return worker_.get(); }

private:
    void deliver();

    std::shared_ptr<LatestFrameSlot> slot_;
    std::unique_ptr<FrameWorker> worker_;
    QThread thread_;
};

} // namespace coopdyna
