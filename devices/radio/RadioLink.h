// The radio link as the rest of the program sees it: owns the worker and its thread, queues every
// call.
#pragma once

#include "control/DriveCommand.h"
#include "radio/RadioLinkSettings.h"

#include <QObject>
#include <QThread>
#include <chrono>
#include <functional>
#include <optional>
#include <vector>

namespace coopdyna::radio {

class RadioWorker;

class RadioLink : public QObject {
    Q_OBJECT
public:
    explicit RadioLink(RadioLinkSettings settings, QObject* parent = nullptr);
    // Stops all robots, closes the port and waits for the thread (never terminate()).
    ~RadioLink() override;

    const RadioLinkSettings& settings() const { return settings_; }
    bool isConnected() const;
    long long bytesWritten() const;
    // When the first stop frame after the last setEmergencyStop(true) was written to the port
    // (steady clock), or nullopt while it has not been.
    std::optional<std::chrono::steady_clock::time_point> emergencyStopWrittenAt() const;
    // The byte of the written stream at which the last engagement's first stop frame starts: what
    // bytesWritten() was when the engagement reached the radio thread; nullopt before the first.
    std::optional<long long> emergencyStopEngagedAtByte() const;
    // From a frame's capture to the first radio frame written to the port whose commands were
    // computed from it (ms), for every sample since the last call; thread-safe.
    std::vector<double> takeLatencySamples();

    void connectToPort();
    void disconnectFromPort();
    // `sourceNs`: when the camera frame behind the commands was captured (steady clock ns; 0: not
    // known); see takeLatencySamples().
    void setCommands(const std::vector<DriveCommand>& commands, long long sourceNs = 0);
    void setEmergencyStop(bool engaged);
    // Runs `f` on the radio thread, queued after the calls made so far (drills and tests: a radio
    // thread kept busy).
    void runOnRadioThread(std::function<void()> f);

signals:
    void connected();
    void disconnected();
    void errorOccurred(const QString& message);

private:
    RadioLinkSettings settings_;
    QThread thread_;
    RadioWorker* worker_; // owned: deleted on its own thread when the thread finishes
};

} // namespace coopdyna::radio
