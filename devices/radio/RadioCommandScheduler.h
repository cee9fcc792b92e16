// Which frame the station sends next and when: latest command per robot, paced to the link's
// airtime.
#pragma once

#include "control/DriveCommand.h"

#include <cstdint>
#include <vector>

namespace coopdyna::radio {

// Seconds an 8N1 link needs for `bytes` bytes at `baud` (10 bits per byte: start, 8 data, stop).
constexpr double airtime(std::size_t bytes, int baud) {
    return static_cast<double>(bytes) * 10.0 / baud;
}

class RadioCommandScheduler {
public:
    RadioCommandScheduler(int robots, int baud);

    int robots() const { return static_cast<int>(latest_.size()); }
    int baud() const { return baud_; }

    // The newest command replaces the older one: a robot never gets a stale command queued behind.
    void setCommand(int robot, const DriveCommand& command);
    void setCommands(const std::vector<DriveCommand>& commands);
    void stopAll();
    const DriveCommand& command(int robot) const {
        return latest_[static_cast<std::size_t>(robot)];
    }

    // The next frame to write if the previous one has left the link by time `now` (s), else empty.
    // Frames go round the robot groups (16 robots per frame), so every robot is served in turn.
    std::vector<std::uint8_t> takeFrame(double now);
    // The time at which the link is free for the next frame.
    double busyUntil() const { return busyUntil_; }
    // Forget the airtime book-keeping (a new connection starts with an empty link).
    void resetLink(double now) { busyUntil_ = now; }

private:
    std::vector<DriveCommand> latest_;
    int baud_;
    int nextGroup_ = 0;
    double busyUntil_ = 0.0;
};

} // namespace coopdyna::radio
