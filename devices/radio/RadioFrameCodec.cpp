#include "radio/RadioFrameCodec.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace coopdyna::radio {

namespace {

// The group a sync byte announces, or -1 if the byte is no sync byte.
int groupOfSync(std::uint8_t b) {
    return b >= kFirstSyncByte ? (b - kFirstSyncByte) >> 4 : -1;
}

} // namespace

std::uint8_t crc8(std::span<const std::uint8_t> bytes) {
    std::uint8_t crc = 0;
    for (std::uint8_t b : bytes) {
        crc ^= b;
        for (int bit = 0; bit < 8; ++bit)
            crc = static_cast<std::uint8_t>((crc & 0x80) ? (crc << 1) ^ 0x07 : crc << 1);
    }
    return crc;
}

std::uint8_t encodeCommand(const DriveCommand& c) {
    const double d = std::isfinite(c.differential) ? std::clamp(c.differential, -1.0, 1.0) : 0.0;
    const int q = static_cast<int>(std::lround(d * kDifferentialSteps));
    return static_cast<std::uint8_t>((c.drive ? 96 : 0) + kDifferentialSteps + q);
}

bool isCommandByte(std::uint8_t byte) {
    return byte < kFirstSyncByte && byte % 96 != 95;
}

DriveCommand decodeCommand(std::uint8_t byte) {
    if (!isCommandByte(byte)) return DriveCommand::stop();
    const int q = byte % 96 - kDifferentialSteps;
    return {byte >= 96, static_cast<double>(q) / kDifferentialSteps};
}

std::vector<std::uint8_t> encodeFrame(int group, std::span<const DriveCommand> commands) {
    const int n = static_cast<int>(commands.size());
    if (group < 0 || group >= kMaxGroups)
        throw std::invalid_argument("radio frame group out of range");
    if (n < 1 || n > kRobotsPerFrame)
        throw std::invalid_argument("a radio frame carries 1..16 commands");
    std::vector<std::uint8_t> frame;
    frame.reserve(static_cast<std::size_t>(frameSize(n)));
    frame.push_back(static_cast<std::uint8_t>(kFirstSyncByte + (group << 4) + (n - 1)));
    for (const DriveCommand& c : commands)
        frame.push_back(encodeCommand(c));
    frame.push_back(crc8(frame));
    return frame;
}

std::vector<std::vector<std::uint8_t>> encodeTeam(std::span<const DriveCommand> commands) {
    const int n = static_cast<int>(commands.size());
    if (n < 1 || n > kMaxRobots)
        throw std::invalid_argument("a team has 1..64 robots on the radio");
    std::vector<std::vector<std::uint8_t>> frames;
    for (int first = 0; first < n; first += kRobotsPerFrame)
        frames.push_back(
            encodeFrame(first / kRobotsPerFrame,
                        commands.subspan(first, std::min(kRobotsPerFrame, n - first))));
    return frames;
}

std::vector<RadioFrame> RadioFrameDecoder::feed(std::span<const std::uint8_t> bytes) {
    std::vector<RadioFrame> out;
    for (std::uint8_t b : bytes)
        feed(b, [&](const RadioFrame& f) { out.push_back(f); });
    return out;
}

void RadioFrameDecoder::feed(std::uint8_t byte,
                             const std::function<void(const RadioFrame&)>& onFrame) {
    buffer_.push_back(byte);
    scan(onFrame);
}

void RadioFrameDecoder::scan(const std::function<void(const RadioFrame&)>& onFrame) {
    std::size_t start = 0;
    while (start < buffer_.size()) {
        const int group = groupOfSync(buffer_[start]);
        if (group < 0) {
            ++start;
            ++discarded_;
            continue;
        }
        const int n = (buffer_[start] & 0x0F) + 1;
        const auto size = static_cast<std::size_t>(frameSize(n));
        if (buffer_.size() - start < size) break; // wait for the rest of the frame
        const std::span<const std::uint8_t> body(buffer_.data() + start, size - 1);
        const bool wellFormed = std::all_of(body.begin() + 1, body.end(), isCommandByte);
        if (!wellFormed || crc8(body) != buffer_[start + size - 1]) {
            ++start; // a false sync or a corrupted frame: look for the next sync byte
            ++discarded_;
            continue;
        }
        RadioFrame frame{group, {}};
        frame.commands.reserve(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i)
            frame.commands.push_back(decodeCommand(body[1 + i]));
        ++accepted_;
        start += size;
        onFrame(frame);
    }
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start));
}

std::optional<DriveCommand> RobotRadioReceiver::feed(std::span<const std::uint8_t> bytes) {
    std::optional<DriveCommand> mine;
    for (std::uint8_t b : bytes)
        decoder_.feed(b, [&](const RadioFrame& f) {
            const int slot = robot_ - f.group * kRobotsPerFrame;
            if (slot >= 0 && slot < static_cast<int>(f.commands.size())) {
                mine = f.commands[static_cast<std::size_t>(slot)];
                ++received_;
            }
        });
    return mine;
}

} // namespace coopdyna::radio
