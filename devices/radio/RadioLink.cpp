#include "radio/RadioLink.h"

#include "radio/RadioWorker.h"

namespace coopdyna::radio {

RadioLink::RadioLink(RadioLinkSettings settings, QObject* parent)
    : QObject(parent), settings_(std::move(settings)), worker_(new RadioWorker(settings_)) {
    worker_->moveToThread(&thread_);
    connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
    connect(worker_, &RadioWorker::connected, this, &RadioLink::connected, Qt::QueuedConnection);
    connect(worker_, &RadioWorker::disconnected, this, &RadioLink::disconnected,
            Qt::QueuedConnection);
    connect(worker_, &RadioWorker::errorOccurred, this, &RadioLink::errorOccurred,
            Qt::QueuedConnection);
    thread_.setObjectName(QStringLiteral("radio"));
    thread_.start();
}

RadioLink::~RadioLink() {
    QMetaObject::invokeMethod(worker_, &RadioWorker::shutdown, Qt::BlockingQueuedConnection);
    thread_.quit();
    thread_.wait();
}

bool RadioLink::isConnected() const {
    return worker_->isConnected();
}
long long RadioLink::bytesWritten() const {
    return worker_->bytesWritten();
}
std::optional<std::chrono::steady_clock::time_point> RadioLink::emergencyStopWrittenAt() const {
    const long long ns = worker_->emergencyStopWrittenNs();
    if (ns == 0) return std::nullopt;
    return std::chrono::steady_clock::time_point(std::chrono::nanoseconds(ns));
}

std::optional<long long> RadioLink::emergencyStopEngagedAtByte() const {
    const long long at = worker_->emergencyStopEngagedAtByte();
    if (at < 0) return std::nullopt;
    return at;
}

void RadioLink::connectToPort() {
    QMetaObject::invokeMethod(worker_, &RadioWorker::connectToPort, Qt::QueuedConnection);
}

void RadioLink::disconnectFromPort() {
    QMetaObject::invokeMethod(worker_, &RadioWorker::disconnectFromPort, Qt::QueuedConnection);
}

void RadioLink::setCommands(const std::vector<DriveCommand>& commands, long long sourceNs) {
    QMetaObject::invokeMethod(
        worker_, [w = worker_, commands, sourceNs] { w->setCommands(commands, sourceNs); },
        Qt::QueuedConnection);
}

void RadioLink::runOnRadioThread(std::function<void()> f) {
    QMetaObject::invokeMethod(worker_, std::move(f), Qt::QueuedConnection);
}

std::vector<double> RadioLink::takeLatencySamples() {
    return worker_->takeLatencySamples();
}

void RadioLink::setEmergencyStop(bool engaged) {
    QMetaObject::invokeMethod(
        worker_, [w = worker_, engaged] { w->setEmergencyStop(engaged); }, Qt::QueuedConnection);
}

} // namespace coopdyna::radio
