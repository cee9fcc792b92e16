#include "radio/RadioWorker.h"

#include "radio/RadioFrameCodec.h"

#include <QLoggingCategory>
#include <algorithm>
#include <chrono>

Q_LOGGING_CATEGORY(lcRadio, "coopdyna.radio")

namespace coopdyna::radio {

RadioWorker::RadioWorker(RadioLinkSettings settings)
    : settings_(std::move(settings)), scheduler_(settings_.robots, settings_.baud),
      backoffMs_(settings_.reconnectMinMs), latest_(static_cast<std::size_t>(settings_.robots)) {}

RadioWorker::~RadioWorker() = default;

void RadioWorker::connectToPort() {
    wanted_ = true;
    if (!clock_.isValid()) clock_.start();
    if (!pacer_) {
        pacer_ = std::make_unique<QTimer>();
        pacer_->setTimerType(Qt::PreciseTimer);
        pacer_->setInterval(settings_.pollIntervalMs);
        connect(pacer_.get(), &QTimer::timeout, this, &RadioWorker::pace);
        reconnect_ = std::make_unique<QTimer>();
        reconnect_->setSingleShot(true);
        connect(reconnect_.get(), &QTimer::timeout, this, &RadioWorker::connectToPort);
    }
    if (port_) return;
    auto port = std::make_unique<QSerialPort>();
    port->setPortName(settings_.portName);
    if (!port->open(QIODevice::ReadWrite)) {
        report(QStringLiteral("radio: cannot open %1: %2")
                   .arg(settings_.portName, port->errorString()));
        scheduleReconnect();
        return;
    }
    const bool configured =
        port->setBaudRate(settings_.baud) && port->setDataBits(QSerialPort::Data8) &&
        port->setParity(QSerialPort::NoParity) && port->setStopBits(QSerialPort::OneStop) &&
        port->setFlowControl(QSerialPort::NoFlowControl);
    if (!configured) {
        report(QStringLiteral("radio: cannot configure %1 for %2 8N1: %3")
                   .arg(settings_.portName)
                   .arg(settings_.baud)
                   .arg(port->errorString()));
        port->close();
        scheduleReconnect();
        return;
    }
    connect(port.get(), &QSerialPort::errorOccurred, this, &RadioWorker::onPortError);
    // The robots never answer; whatever arrives is drained so the buffer cannot grow.
    connect(port.get(), &QSerialPort::readyRead, this, [p = port.get()] { p->readAll(); });
    port_ = std::move(port);
    scheduler_.resetLink(clock_.elapsed() / 1000.0);
    backoffMs_ = settings_.reconnectMinMs;
    errorReported_ = false;
    connected_ = true;
    qCInfo(lcRadio) << "connected to" << settings_.portName << settings_.baud << "baud";
    pacer_->start();
    emit connected();
}

void RadioWorker::setCommands(const std::vector<DriveCommand>& commands, long long sourceNs) {
    if (sourceNs > pendingSourceNs_) pendingSourceNs_ = sourceNs;
    latest_ = commands;
    latest_.resize(static_cast<std::size_t>(settings_.robots));
    if (!emergencyStop_) scheduler_.setCommands(latest_);
}

void RadioWorker::setEmergencyStop(bool engaged) {
    emergencyStop_ = engaged;
    if (engaged) {
        stopPending_ = true;
        stopWrittenNs_ = 0;
        stopEngagedAtByte_ = bytesWritten_.load();
        scheduler_.stopAll();
        pace(); // now, not at the next poll, if the link is free (on the wire within a frame time)
        qCWarning(lcRadio) << "emergency stop engaged";
    } else {
        scheduler_.setCommands(latest_);
        qCInfo(lcRadio) << "emergency stop released";
    }
}

// Writes the next frame when the previous one has had its airtime, so nothing queues up in the OS
// buffer and every frame carries the newest commands (docs/radio-protocol.md, "pacing").
void RadioWorker::pace() {
    if (!port_) return;
    const std::vector<std::uint8_t> frame = scheduler_.takeFrame(clock_.elapsed() / 1000.0);
    if (frame.empty()) return;
    const qint64 n = port_->write(reinterpret_cast<const char*>(frame.data()),
                                  static_cast<qint64>(frame.size()));
    if (n != static_cast<qint64>(frame.size())) {
        lose(QStringLiteral("radio: write to %1 failed: %2")
                 .arg(settings_.portName, port_->errorString()));
        return;
    }
    bytesWritten_ += n;
    port_->flush(); // to the OS now: QSerialPort would otherwise write at the next event-loop pass
    const long long nowNs = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                std::chrono::steady_clock::now().time_since_epoch())
                                .count();
    if (stopPending_) {
        stopPending_ = false;
        stopWrittenNs_ = nowNs;
    }
    // The first frame on the wire that carries commands computed from a newer camera frame.
    if (!emergencyStop_ && pendingSourceNs_ > measuredSourceNs_) {
        measuredSourceNs_ = pendingSourceNs_;
        constexpr std::size_t kMaxSamples = 1 << 20;
        const std::lock_guard lock(samplesMutex_);
        if (samples_.size() < kMaxSamples)
            samples_.push_back(static_cast<double>(nowNs - pendingSourceNs_) / 1e6);
    }
}

std::vector<double> RadioWorker::takeLatencySamples() {
    const std::lock_guard lock(samplesMutex_);
    std::vector<double> out;
    out.swap(samples_);
    return out;
}

void RadioWorker::onPortError(QSerialPort::SerialPortError error) {
    if (error == QSerialPort::NoError || error == QSerialPort::TimeoutError) return;
    if (!port_) return;
    // A hang-up (adapter unplugged, the pty's other side closed) reaches QSerialPort as a read of
    // 0 bytes, reported as ReadError with whatever errno an earlier call left behind
    // ("Inappropriate ioctl for device", "No such file or directory"): say what happened, keep Qt's
    // text after it.
    const bool gone = error == QSerialPort::ReadError || error == QSerialPort::ResourceError;
    const QString why =
        gone ? QStringLiteral("radio: %1: the port went away (%2)")
                   .arg(settings_.portName, port_->errorString())
             : QStringLiteral("radio: %1: %2").arg(settings_.portName, port_->errorString());
    // Not from inside the port's own signal: closing it there pulls its notifiers from under it.
    QMetaObject::invokeMethod(
        this,
        [this, why, port = port_.get()] {
            if (port_.get() == port) lose(why);
        },
        Qt::QueuedConnection);
}

// The port went away (unplugged, pty closed): close quietly, report once, retry with backoff.
void RadioWorker::lose(const QString& why) {
    report(why);
    closePort();
    scheduleReconnect();
}

void RadioWorker::closePort() {
    if (pacer_) pacer_->stop();
    if (!port_) return;
    std::unique_ptr<QSerialPort> port = std::move(port_);
    port->disconnect(this);
    port->close();
    port.release()->deleteLater(); // we may be inside one of its signals
    const bool was = connected_.exchange(false);
    if (was) {
        qCInfo(lcRadio) << "disconnected from" << settings_.portName;
        emit disconnected();
    }
}

void RadioWorker::scheduleReconnect() {
    if (!wanted_ || !reconnect_) return;
    reconnect_->start(backoffMs_);
    backoffMs_ = std::min(backoffMs_ * 2, settings_.reconnectMaxMs);
}

void RadioWorker::report(const QString& message) {
    if (errorReported_) return;
    errorReported_ = true;
    qCWarning(lcRadio).noquote() << message;
    emit errorOccurred(message);
}

// A full round of stop frames, written now and waited for (we are on the worker thread), so every
// robot stops before the port closes. The robots' watchdog is the backstop if this fails.
void RadioWorker::writeStopRound() {
    if (!port_) return;
    RadioCommandScheduler stops(settings_.robots, settings_.baud);
    const int groups = (settings_.robots + kRobotsPerFrame - 1) / kRobotsPerFrame;
    for (int g = 0; g < groups; ++g) {
        const auto frame = stops.takeFrame(stops.busyUntil());
        bytesWritten_ += port_->write(reinterpret_cast<const char*>(frame.data()),
                                      static_cast<qint64>(frame.size()));
    }
    const int airtimeMs =
        static_cast<int>(
            airtime(static_cast<std::size_t>(settings_.robots + 2 * groups), settings_.baud) *
            1000) +
        100;
    while (port_->bytesToWrite() > 0 && port_->waitForBytesWritten(airtimeMs)) {
    }
    port_->flush();
}

void RadioWorker::disconnectFromPort() {
    wanted_ = false;
    if (reconnect_) reconnect_->stop();
    writeStopRound();
    closePort();
}

void RadioWorker::shutdown() {
    disconnectFromPort();
    pacer_.reset();
    reconnect_.reset();
}

} // namespace coopdyna::radio
