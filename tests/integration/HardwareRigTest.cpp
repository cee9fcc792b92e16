// rig::HardwareRig on a pty: stopping a trial never waits for the radio thread, and E-STOP reaches
// the wire without the owner's (UI) thread.
#include "rig/HardwareRig.h"

#include "radio/PseudoTerminal.h"
#include "radio/RadioCommandScheduler.h"
#include "radio/RadioFrameCodec.h"
#include "radio/RadioLink.h"

#include <QSemaphore>
#include <QSignalSpy>
#include <QTest>
#include <QThread>
#include <atomic>
#include <chrono>
#include <gtest/gtest.h>
#include <iostream>
#include <thread>

using namespace coopdyna;
using namespace coopdyna::rig;

namespace {

Maze corridor() {
    Maze m(1, 4, 0.25);
    m.setMarkedHome(1, Cell{0, 0});
    m.setGoal({0, 3});
    return m;
}

std::unique_ptr<RigTrialSupervisor> oneRobotTrial() {
    ExperimentConfig config;
    config.mode = ExperimentMode::Symmetric;
    config.robots = 1;
    config.trials = 1;
    return std::make_unique<RigTrialSupervisor>(corridor(), config, ControllerParameters{}, 1);
}

HardwareRigSettings settingsFor(const radio::PseudoTerminal& pty) {
    HardwareRigSettings s;
    s.camera = QStringLiteral("http://127.0.0.1:9/none.mjpg"); // refused: no camera in these tests
    s.serial = QString::fromStdString(pty.slavePath());
    s.baud = 1200;
    s.displayFps = 0;
    return s;
}

} // namespace

// stop() hands the runner and the link to the teardown thread and returns: with the radio thread
// held busy (as by a slow port), it returns all the same, and the teardown finishes (a round of
// stop frames on the pty) once the radio thread is free.
TEST(HardwareRig, StopReturnsWhileTheRadioThreadIsBusy) {
    radio::PseudoTerminal pty;
    HardwareRig rig(settingsFor(pty));
    QSignalSpy connected(&rig, &HardwareRig::radioConnected);
    ASSERT_TRUE(rig.startTrial(oneRobotTrial(), CameraGroundMap{}).isEmpty());
    ASSERT_TRUE(connected.wait(3000));

    QSemaphore release;
    std::atomic<bool> busy{false};
    rig.link()->runOnRadioThread([&] {
        busy = true;
        release.acquire();
    });
    ASSERT_TRUE(QTest::qWaitFor([&] { return busy.load(); }, 3000));
    // Only if stop() blocked: free the radio thread after 20 s so that the test fails, not hangs.
    QSemaphore returned;
    std::atomic<bool> watchdogFired{false};
    std::thread watchdog([&] {
        if (!returned.tryAcquire(1, 20000)) {
            watchdogFired = true;
            release.release();
        }
    });
    rig.stopTrial();
    returned.release();
    watchdog.join();
    EXPECT_FALSE(watchdogFired) << "stopTrial() waited for the radio thread";
    EXPECT_FALSE(rig.trialRunning());
    EXPECT_TRUE(rig.tearingDown() || watchdogFired);
    pty.readAvailable(); // what was written before the stop
    if (!watchdogFired) release.release();
    rig.waitForTeardown();
    EXPECT_FALSE(rig.tearingDown());
    // The teardown's round of stop frames reached the robots.
    radio::RadioFrameDecoder decoder;
    const auto frames = decoder.feed(pty.readAvailable());
    ASSERT_FALSE(frames.empty());
    EXPECT_EQ(frames.back().commands, std::vector<DriveCommand>{DriveCommand::stop()});
}

// E-STOP goes from the caller straight to the radio thread: written to the port while the owner's
// thread is blocked for a second, and the frames after it are stops.
TEST(HardwareRig, EmergencyStopReachesTheWireWhileTheOwnerThreadIsBlocked) {
    radio::PseudoTerminal pty;
    HardwareRig rig(settingsFor(pty));
    QSignalSpy connected(&rig, &HardwareRig::radioConnected);
    ASSERT_TRUE(rig.startTrial(oneRobotTrial(), CameraGroundMap{}).isEmpty());
    ASSERT_TRUE(connected.wait(3000));
    ASSERT_TRUE(QTest::qWaitFor([&] { return rig.link()->bytesWritten() > 0; }, 3000));
    EXPECT_FALSE(rig.link()->emergencyStopWrittenAt());

    const auto requested = std::chrono::steady_clock::now();
    rig.setEmergencyStop(true);
    QThread::msleep(1000); // the owner (UI) thread does nothing for a second
    const auto unblocked = std::chrono::steady_clock::now();
    const auto written = rig.link()->emergencyStopWrittenAt();
    ASSERT_TRUE(written.has_value()) << "E-STOP waited for the owner's thread";
    EXPECT_LT(*written, unblocked);
    const double ms = std::chrono::duration<double, std::milli>(*written - requested).count();
    const double frameMs =
        radio::airtime(static_cast<std::size_t>(radio::frameSize(1)), 1200) * 1000.0;
    std::cout << "[ measure  ] E-STOP on the wire " << ms
              << " ms after the request (one frame: " << frameMs << " ms)\n";
    radio::RadioFrameDecoder decoder;
    const auto frames = decoder.feed(pty.readAvailable());
    ASSERT_FALSE(frames.empty());
    EXPECT_EQ(frames.back().commands, std::vector<DriveCommand>{DriveCommand::stop()});
}
