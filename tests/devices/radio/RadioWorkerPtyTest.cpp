#include "radio/PseudoTerminal.h"
#include "radio/RadioFrameCodec.h"
#include "radio/RadioLink.h"

#include <QDir>
#include <QFile>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <chrono>
#include <gtest/gtest.h>
#include <memory>

using namespace coopdyna;
using namespace coopdyna::radio;

namespace {

RadioLinkSettings settingsFor(const QString& port, int robots, int baud = 1200) {
    RadioLinkSettings s;
    s.portName = port;
    s.robots = robots;
    s.baud = baud;
    s.reconnectMinMs = 50;
    s.reconnectMaxMs = 200;
    return s;
}

// Decodes what the pty master has received until `done` holds or `ms` pass.
template <typename Done>
std::vector<RadioFrame> collect(PseudoTerminal& pty, RadioFrameDecoder& decoder, int ms,
                                Done done) {
    std::vector<RadioFrame> frames;
    static_cast<void>(QTest::qWaitFor(
        [&] {
            for (auto& f : decoder.feed(pty.readAvailable()))
                frames.push_back(f);
            return done(frames);
        },
        ms));
    return frames;
}

} // namespace

TEST(RadioWorkerPty, CommandsArriveOnTheRealTty) {
    PseudoTerminal pty;
    RadioLink link(settingsFor(QString::fromStdString(pty.slavePath()), 3));
    QSignalSpy connected(&link, &RadioLink::connected);
    link.connectToPort();
    ASSERT_TRUE(connected.wait(2000));
    const std::vector<DriveCommand> cmds{{true, 0.5}, {false, -1.0}, {true, 0.0}};
    link.setCommands(cmds);
    RadioFrameDecoder decoder;
    std::vector<DriveCommand> expected;
    for (const auto& c : cmds)
        expected.push_back(decodeCommand(encodeCommand(c)));
    const auto frames = collect(pty, decoder, 3000, [&](const std::vector<RadioFrame>& f) {
        return !f.empty() && f.back().commands == expected;
    });
    ASSERT_FALSE(frames.empty());
    EXPECT_EQ(frames.back().commands, expected);
}

TEST(RadioWorkerPty, PacesTheLinkToBaudOverTen) {
    PseudoTerminal pty;
    const int baud = 1200;
    RadioLink link(settingsFor(QString::fromStdString(pty.slavePath()), 16, baud));
    QSignalSpy connected(&link, &RadioLink::connected);
    link.connectToPort();
    ASSERT_TRUE(connected.wait(2000));
    // The pty drains instantly, so only the pacer can hold the rate down.
    std::size_t bytes = 0;
    const auto start = std::chrono::steady_clock::now();
    static_cast<void>(QTest::qWaitFor(
        [&] {
            bytes += pty.readAvailable().size();
            return false;
        },
        2000));
    bytes += pty.readAvailable().size();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LE(static_cast<double>(bytes), seconds * baud / 10.0 + 2 * frameSize(16));
    EXPECT_GE(static_cast<double>(bytes), 0.5 * seconds * baud / 10.0); // and it does send
}

TEST(RadioWorkerPty, EmergencyStopSendsStopsToEveryRobot) {
    PseudoTerminal pty;
    RadioLink link(settingsFor(QString::fromStdString(pty.slavePath()), 2));
    QSignalSpy connected(&link, &RadioLink::connected);
    link.connectToPort();
    ASSERT_TRUE(connected.wait(2000));
    link.setCommands({{true, 0.2}, {true, 0.3}});
    RadioFrameDecoder decoder;
    collect(pty, decoder, 2000, [](const std::vector<RadioFrame>& f) {
        return !f.empty() && f.back().commands[0].drive;
    });
    link.setEmergencyStop(true);
    link.setCommands({{true, 0.2}, {true, 0.3}}); // ignored while engaged
    const std::vector<DriveCommand> stops(2, DriveCommand::stop());
    auto frames = collect(pty, decoder, 2000, [&](const std::vector<RadioFrame>& f) {
        return f.size() >= 3 && f.back().commands == stops;
    });
    ASSERT_GE(frames.size(), 3u);
    EXPECT_EQ(frames.back().commands, stops);
}

TEST(RadioWorkerPty, StopsAreWrittenOnShutdown) {
    PseudoTerminal pty;
    RadioFrameDecoder decoder;
    {
        RadioLink link(settingsFor(QString::fromStdString(pty.slavePath()), 20));
        QSignalSpy connected(&link, &RadioLink::connected);
        link.connectToPort();
        ASSERT_TRUE(connected.wait(2000));
        std::vector<DriveCommand> moving(20, DriveCommand{true, 0.1});
        link.setCommands(moving);
        collect(pty, decoder, 3000, [](const std::vector<RadioFrame>& f) {
            return f.size() >= 2 && f.back().commands[0].drive;
        });
    } // the destructor stops every robot
    const auto frames = decoder.feed(pty.readAvailable());
    ASSERT_GE(frames.size(), 2u);
    // The last round covers both groups with stops.
    const RadioFrame& a = frames[frames.size() - 2];
    const RadioFrame& b = frames[frames.size() - 1];
    EXPECT_NE(a.group, b.group);
    for (const auto* f : {&a, &b})
        for (const auto& c : f->commands)
            EXPECT_EQ(c, DriveCommand::stop());
}

TEST(RadioWorkerPty, ALostPortIsReportedOnceAndTheLinkReconnects) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString alias = dir.filePath("radio"); // a stable name, like a udev symlink
    auto pty = std::make_unique<PseudoTerminal>();
    ASSERT_TRUE(QFile::link(QString::fromStdString(pty->slavePath()), alias));
    RadioLink link(settingsFor(alias, 1));
    QSignalSpy connected(&link, &RadioLink::connected);
    QSignalSpy disconnected(&link, &RadioLink::disconnected);
    QSignalSpy errors(&link, &RadioLink::errorOccurred);
    link.connectToPort();
    ASSERT_TRUE(connected.wait(2000));
    // Unplugged: the device goes and so does its name (as udev removes the symlink). Keeping the
    // alias on the closed pty's path was a race: another test running at the same time could be
    // given the same /dev/pts number, and the link then connected to that test's terminal.
    pty->close();
    ASSERT_TRUE(QFile::remove(alias));
    ASSERT_TRUE(QTest::qWaitFor([&] { return disconnected.count() == 1; }, 3000));
    EXPECT_FALSE(link.isConnected());
    // Several reconnect attempts fail meanwhile (the alias is gone): one report only.
    QTest::qWait(600);
    EXPECT_EQ(errors.count(), 1);
    // Plugged back in under the same name.
    auto again = std::make_unique<PseudoTerminal>();
    ASSERT_TRUE(QFile::link(QString::fromStdString(again->slavePath()), alias));
    ASSERT_TRUE(QTest::qWaitFor([&] { return connected.count() == 2; }, 3000));
    EXPECT_TRUE(link.isConnected());
    link.setCommands({{true, 0.0}});
    RadioFrameDecoder decoder;
    const auto frames = collect(*again, decoder, 2000, [](const std::vector<RadioFrame>& f) {
        return !f.empty() && f.back().commands[0].drive;
    });
    ASSERT_FALSE(frames.empty());
    EXPECT_TRUE(frames.back().commands[0].drive);
    EXPECT_EQ(errors.count(), 1);
}

TEST(RadioWorkerPty, AMissingPortIsReportedOnce) {
    RadioLink link(settingsFor("/nonexistent/tty-coopdyna", 1));
    QSignalSpy errors(&link, &RadioLink::errorOccurred);
    link.connectToPort();
    ASSERT_TRUE(errors.wait(2000));
    QTest::qWait(500); // several retries
    EXPECT_EQ(errors.count(), 1);
    EXPECT_TRUE(errors.at(0).at(0).toString().contains("/nonexistent/tty-coopdyna"));
    EXPECT_FALSE(link.isConnected());
}
