#include "vision/ThreadedFrameSource.h"

namespace coopdyna {

ThreadedFrameSource::ThreadedFrameSource(std::shared_ptr<LatestFrameSlot> slot,
                                         std::unique_ptr<FrameWorker> worker,
                                         const QString& threadName, QObject* parent)
    : FrameSource(parent), slot_(std::move(slot)), worker_(std::move(worker)) {
    qRegisterMetaType<coopdyna::VideoFrame>();
    thread_.setObjectName(threadName);
    worker_->moveToThread(&thread_);
    // All queued: the worker's thread never touches this object, only the slot and these events.
    connect(worker_.get(), &FrameWorker::frameAvailable, this, &ThreadedFrameSource::deliver,
            Qt::QueuedConnection);
    connect(worker_.get(), &FrameWorker::fpsMeasured, this, &FrameSource::fpsMeasured,
            Qt::QueuedConnection);
    connect(worker_.get(), &FrameWorker::error, this, &FrameSource::error, Qt::QueuedConnection);
    connect(worker_.get(), &FrameWorker::endOfStream, this, &FrameSource::endOfStream,
            Qt::QueuedConnection);
}

ThreadedFrameSource::~ThreadedFrameSource() {
    if (thread_.isRunning()) {
        // Stop the worker's timers on its own thread, then end the thread; never terminate().
        QMetaObject::invokeMethod(worker_.get(), &FrameWorker::stop, Qt::BlockingQueuedConnection);
        thread_.quit();
        thread_.wait();
    }
    worker_.reset(); // its thread has finished: no event can reach it any more
}

void ThreadedFrameSource::start() {
    if (!thread_.isRunning()) thread_.start();
    QMetaObject::invokeMethod(worker_.get(), &FrameWorker::start, Qt::QueuedConnection);
}

void ThreadedFrameSource::stop() {
    if (thread_.isRunning())
        QMetaObject::invokeMethod(worker_.get(), &FrameWorker::stop, Qt::QueuedConnection);
}

void ThreadedFrameSource::deliver() {
    std::optional<VideoFrame> frame = slot_->take();
    if (!frame) return;
    emit frameReady(*frame);
    QMetaObject::invokeMethod(worker_.get(), &FrameWorker::frameTaken, Qt::QueuedConnection);
}

} // namespace coopdyna
