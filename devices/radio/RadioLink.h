// The radio link as the rest of the program sees it: owns the worker and its thread, queues every
// call.
#pragma once

#include "control/DriveCommand.h"
#include "radio/RadioLinkSettings.h"

#include <QObject>
#include <QThread>
#include <chrono>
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

    void connectToPort();
    void disconnectFromPort();
    void setCommands(const std::vector<DriveCommand>& commands);
    void setEmergencyStop(bool engaged);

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
