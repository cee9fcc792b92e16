#include "radio/RadioCommandScheduler.h"

#include "radio/RadioFrameCodec.h"

#include <algorithm>
#include <span>
#include <stdexcept>

namespace coopdyna::radio {

RadioCommandScheduler::RadioCommandScheduler(int robots, int baud) : baud_(baud) {
    if (robots < 1 || robots > kMaxRobots)
        throw std::invalid_argument("the radio serves 1..64 robots");
    if (baud <= 0) throw std::invalid_argument("baud must be positive");
    latest_.resize(static_cast<std::size_t>(robots));
}

void RadioCommandScheduler::setCommand(int robot, const DriveCommand& command) {
    if (robot < 0 || robot >= robots()) throw std::out_of_range("no such robot on the radio");
    latest_[static_cast<std::size_t>(robot)] = command;
}

void RadioCommandScheduler::setCommands(const std::vector<DriveCommand>& commands) {
    for (std::size_t r = 0; r < commands.size() && r < latest_.size(); ++r)
        latest_[r] = commands[r];
}

void RadioCommandScheduler::stopAll() {
    std::fill(latest_.begin(), latest_.end(), DriveCommand::stop());
}

std::vector<std::uint8_t> RadioCommandScheduler::takeFrame(double now) {
    if (now < busyUntil_) return {};
    const int groups = (robots() + kRobotsPerFrame - 1) / kRobotsPerFrame;
    const int group = nextGroup_ % groups;
    nextGroup_ = (group + 1) % groups;
    const int first = group * kRobotsPerFrame;
    const int count = std::min(kRobotsPerFrame, robots() - first);
    std::vector<std::uint8_t> frame =
        encodeFrame(group, std::span<const DriveCommand>(latest_).subspan(
                               static_cast<std::size_t>(first), static_cast<std::size_t>(count)));
    // Back to back frames when the link was busy; from now on when it had been idle.
    busyUntil_ = std::max(busyUntil_, now) + airtime(frame.size(), baud_);
    return frame;
}

} // namespace coopdyna::radio
