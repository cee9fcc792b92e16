// The radio's serial worker: lives on its own thread, owns the QSerialPort, paces frames to the
// airtime.
#pragma once

#include "control/DriveCommand.h"
#include "radio/RadioCommandScheduler.h"
#include "radio/RadioLinkSettings.h"

#include <QElapsedTimer>
#include <QObject>
#include <QSerialPort>
#include <QTimer>
#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

namespace coopdyna::radio {

class RadioWorker : public QObject {
    Q_OBJECT
public:
    explicit RadioWorker(RadioLinkSettings settings);
    ~RadioWorker() override;

    // Set only once the port is open and configured, so it never runs ahead of connected().
    bool isConnected() const { return connected_.load(); }
    long long bytesWritten() const { return bytesWritten_.load(); }
    // Steady-clock nanoseconds when the first frame after the last E-STOP engagement (all stops)
    // was handed to the port; 0 until then. For measuring E-STOP latency.
    long long emergencyStopWrittenNs() const { return stopWrittenNs_.load(); }
    // bytesWritten() when the last E-STOP engagement reached this thread (-1: never engaged): the
    // stream offset at which its first stop frame starts, as the pacer writes whole frames.
    long long emergencyStopEngagedAtByte() const { return stopEngagedAtByte_.load(); }
    // Thread-safe: the capture-to-wire latencies (ms) measured since the last call, oldest first.
    std::vector<double> takeLatencySamples();

    // Slots; call them on the worker's thread (the facade queues them).
    void connectToPort();
    void disconnectFromPort(); // stops all robots first
    // `sourceNs`: steady-clock ns when the camera frame the commands were computed from was
    // captured (0: not known); the first frame written after them is a latency sample.
    void setCommands(const std::vector<DriveCommand>& commands, long long sourceNs = 0);
    void setEmergencyStop(bool engaged); // engaged: every robot gets stop until released
    void shutdown();                     // stops all robots, closes the port, stops the timers

signals:
    void connected();
    void disconnected();
    void
    errorOccurred(const QString& message); // once per connection (or per failed attempt series)

private:
    void pace();
    void onPortError(QSerialPort::SerialPortError error);
    void lose(const QString& why);
    void scheduleReconnect();
    void report(const QString& message);
    void writeStopRound();
    void closePort();

    RadioLinkSettings settings_;
    RadioCommandScheduler scheduler_;
    std::unique_ptr<QSerialPort> port_;
    std::unique_ptr<QTimer> pacer_;
    std::unique_ptr<QTimer> reconnect_;
    QElapsedTimer clock_;
    int backoffMs_;
    bool wanted_ = false;        // the operator wants the link up (reconnect when it drops)
    bool errorReported_ = false; // reset on every successful connect
    bool emergencyStop_ = false;
    std::vector<DriveCommand> latest_;
    std::atomic<bool> connected_{false};
    std::atomic<long long> bytesWritten_{0};
    std::atomic<long long> stopWrittenNs_{0};
    std::atomic<long long> stopEngagedAtByte_{-1};
    bool stopPending_ = false;       // engaged, its first stop frame not written yet
    long long pendingSourceNs_ = 0;  // the capture time behind the newest commands
    long long measuredSourceNs_ = 0; // the capture time of the last latency sample
    std::mutex samplesMutex_;
    std::vector<double> samples_; // capture-to-wire latencies, ms (at most kMaxSamples)
};

} // namespace coopdyna::radio
