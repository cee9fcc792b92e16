#include "RecorderThread.h"

namespace coopdyna {

RecorderThread::RecorderThread(QString directory, QObject* parent)
    : QObject(parent), directory_(std::move(directory)), host_(new QObject),
      recorder_(std::make_shared<SessionRecorder>(directory_)) {
    host_->moveToThread(&thread_);
    thread_.setObjectName(QStringLiteral("recorder"));
    thread_.start();
}

RecorderThread::~RecorderThread() {
    flush();
    thread_.quit();
    thread_.wait();
    delete host_; // its thread has ended
}

void RecorderThread::post(std::function<QString(SessionRecorder&)> write) {
    QMetaObject::invokeMethod(
        host_,
        [this, recorder = recorder_, write = std::move(write)] {
            const QString e = write(*recorder);
            // Queued to this object's (the owner's) thread; the destructor flushes first, so this
            // object is alive while its thread runs writes.
            if (!e.isEmpty()) emit failed(e);
        },
        Qt::QueuedConnection);
}

void RecorderThread::flush() {
    QMetaObject::invokeMethod(
        host_, [] {}, Qt::BlockingQueuedConnection);
}

QStringList RecorderThread::writerThreads() {
    QStringList threads;
    QMetaObject::invokeMethod(
        host_, [&threads, recorder = recorder_] { threads = recorder->writerThreads(); },
        Qt::BlockingQueuedConnection);
    return threads;
}

} // namespace coopdyna
