// libFuzzer target: the robots' radio decoder on an arbitrary byte stream. Properties: the frames
// do not depend on how the stream is cut into reads; every accepted frame is well formed (group
// 0..3, 1..16 commands) and re-encodes to bytes that occur in the stream in that order; every byte
// is either in an accepted frame, discarded, or still buffered; a robot's receiver reports exactly
// the command of the last accepted frame that addresses it.
#include "radio/RadioFrameCodec.h"

#include <algorithm>
#include <cstdlib>

using namespace coopdyna;
using namespace coopdyna::radio;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 2) return 0;
    const int robot = data[0] % kMaxRobots;
    const std::size_t chunk = data[1] % 23 + 1;
    const std::span<const std::uint8_t> stream(data + 2, size - 2);

    RadioFrameDecoder whole;
    const std::vector<RadioFrame> frames = whole.feed(stream);
    RadioFrameDecoder pieces;
    std::vector<RadioFrame> chunked;
    for (std::size_t at = 0; at < stream.size(); at += chunk) {
        const auto part = pieces.feed(stream.subspan(at, std::min(chunk, stream.size() - at)));
        chunked.insert(chunked.end(), part.begin(), part.end());
    }
    if (chunked.size() != frames.size()) std::abort();

    std::size_t searchFrom = 0, frameBytes = 0;
    std::optional<DriveCommand> expected;
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const RadioFrame& f = frames[i];
        if (f.group != chunked[i].group || f.commands != chunked[i].commands) std::abort();
        if (f.group < 0 || f.group >= kMaxGroups || f.commands.empty() ||
            f.commands.size() > static_cast<std::size_t>(kRobotsPerFrame))
            std::abort();
        const std::vector<std::uint8_t> bytes = encodeFrame(f.group, f.commands);
        const auto at = std::search(stream.begin() + static_cast<std::ptrdiff_t>(searchFrom),
                                    stream.end(), bytes.begin(), bytes.end());
        if (at == stream.end()) std::abort();
        searchFrom = static_cast<std::size_t>(at - stream.begin()) + bytes.size();
        frameBytes += bytes.size();
        const int slot = robot - f.group * kRobotsPerFrame;
        if (slot >= 0 && slot < static_cast<int>(f.commands.size()))
            expected = f.commands[static_cast<std::size_t>(slot)];
    }
    if (whole.framesAccepted() != static_cast<long>(frames.size())) std::abort();
    const auto accounted = frameBytes + static_cast<std::size_t>(whole.bytesDiscarded());
    if (accounted > stream.size() ||
        stream.size() - accounted > static_cast<std::size_t>(frameSize(kRobotsPerFrame)))
        std::abort(); // at most one partial frame stays buffered

    RobotRadioReceiver receiver(robot);
    const std::optional<DriveCommand> mine = receiver.feed(stream);
    if (mine != expected) std::abort();
    return 0;
}
