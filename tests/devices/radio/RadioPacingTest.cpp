#include "radio/RadioCommandScheduler.h"
#include "radio/RadioFrameCodec.h"
#include "simulation/SimulatedRadioLink.h"

#include <gtest/gtest.h>

using namespace coopdyna;
using namespace coopdyna::radio;

TEST(RadioCommandScheduler, PacesFramesToTheAirtime) {
    RadioCommandScheduler s(16, 1200);
    std::size_t bytes = 0;
    // Poll every millisecond for 10 s: the scheduler may only hand out what the link can carry.
    for (int ms = 0; ms <= 10000; ++ms)
        bytes += s.takeFrame(ms / 1000.0).size();
    // 120 bytes/s: at most 10 s worth plus the one frame started at t = 0.
    EXPECT_LE(bytes, 1200u + 18u);
    EXPECT_GE(bytes, 1200u - 18u);
}

TEST(RadioCommandScheduler, SendsTheLatestCommandOnly) {
    RadioCommandScheduler s(2, 1200);
    s.setCommand(1, {true, 0.5});
    s.setCommand(1, {true, -0.25});
    RadioFrameDecoder d;
    const auto frames = d.feed(s.takeFrame(0.0));
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].commands[1], decodeCommand(encodeCommand({true, -0.25})));
    EXPECT_TRUE(s.takeFrame(0.001).empty()); // the link is still busy
    s.stopAll();
    const auto stops = d.feed(s.takeFrame(1.0));
    ASSERT_EQ(stops.size(), 1u);
    for (const auto& c : stops[0].commands)
        EXPECT_EQ(c, DriveCommand::stop());
}

TEST(RadioCommandScheduler, ServesEveryGroupInTurn) {
    RadioCommandScheduler s(40, 1200);
    RadioFrameDecoder d;
    std::vector<int> groups;
    for (double t = 0; groups.size() < 6; t += 0.01)
        for (const auto& f : d.feed(s.takeFrame(t)))
            groups.push_back(f.group);
    EXPECT_EQ(groups, (std::vector<int>{0, 1, 2, 0, 1, 2}));
}

TEST(SimulatedRadioLink, DeliversNoFasterThanBaudOverTen) {
    sim::SimulatedRadioLink link(1200);
    link.write(std::vector<std::uint8_t>(600, 0x55));
    EXPECT_EQ(link.deliver(1.0).size(), 120u);
    EXPECT_EQ(link.deliver(1.5).size(), 60u);
    EXPECT_EQ(link.deliver(100.0).size(), 420u);
    // An idle line gives no credit: a later write still takes its airtime.
    link.write(std::vector<std::uint8_t>(12, 0x55));
    EXPECT_EQ(link.deliver(100.05).size(), 6u);
}

TEST(SimulatedRadioLink, BitErrorsAreCaughtAndTheStreamRecovers) {
    sim::SimulatedRadioLink link(1200, 0.01, 7);
    RadioCommandScheduler s(4, 1200);
    s.setCommands({{true, 0.5}, {false, 0}, {true, -1}, {true, 0}});
    RadioFrameDecoder d;
    long frames = 0, good = 0;
    for (int ms = 0; ms <= 20000; ++ms) {
        const double t = ms / 1000.0;
        const auto f = s.takeFrame(t);
        if (!f.empty()) {
            link.write(f);
            ++frames;
        }
        for (const auto& fr : d.feed(link.deliver(t)))
            good +=
                fr.commands ==
                std::vector<DriveCommand>{
                    decodeCommand(encodeCommand({true, 0.5})), {false, 0}, {true, -1}, {true, 0}};
    }
    // 48 bits per frame at 1% bit errors: about 62% of the frames arrive intact. An 8-bit check
    // lets a rare corrupted frame through (docs/radio-protocol.md): far fewer than 1 in 100.
    EXPECT_GE(good * 100, d.framesAccepted() * 99);
    EXPECT_GT(good, frames / 2);
    EXPECT_LT(good, frames);
}
