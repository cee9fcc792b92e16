// rig::HardwareRig on a pty: stopping a trial never waits for the radio thread, E-STOP reaches the
// wire without the owner's (UI) thread, a leg that ended just before a stop is not lost, and the
// robots are tracked and linked before any trial and after one (issue 27).
#include "rig/HardwareRig.h"

#include "radio/PseudoTerminal.h"
#include "radio/RadioCommandScheduler.h"
#include "radio/RadioFrameCodec.h"
#include "radio/RadioLink.h"
#include "rig/LatestPoses.h"
#include "rig/PtyRobotSimulator.h"
#include "support/CorridorMaze.h"

#include <QSemaphore>
#include <QSignalSpy>
#include <QTest>
#include <QThread>
#include <atomic>
#include <chrono>
#include <gtest/gtest.h>
#include <iostream>
#include <mutex>
#include <optional>
#include <thread>
#include <tuple>

using namespace coopdyna;
using namespace coopdyna::rig;

namespace {

std::unique_ptr<RigTrialSupervisor> oneRobotTrial() {
    ExperimentConfig config;
    config.mode = ExperimentMode::Symmetric;
    config.robots = 1;
    config.trials = 1;
    return std::make_unique<RigTrialSupervisor>(coopdyna::testing::corridorMaze(), config,
                                                ControllerParameters{}, 1);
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

// stop() hands the runner to the teardown thread and returns: with the radio thread held busy (as
// by a slow port), it returns all the same; the link stays open and, once the radio thread is
// free, writes the stop frames.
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
    pty.readAvailable(); // what was written before the stop
    if (!watchdogFired) release.release();
    rig.waitForTeardown();
    EXPECT_FALSE(rig.tearingDown());
    // The link stays open after the trial (issue 27: the robots are still reached and shown) and
    // carries the stop the trial's end queued for the radio thread once it is free.
    ASSERT_NE(rig.link(), nullptr);
    radio::RadioFrameDecoder decoder;
    std::vector<radio::RadioFrame> frames;
    ASSERT_TRUE(QTest::qWaitFor(
        [&] {
            for (radio::RadioFrame& f : decoder.feed(pty.readAvailable()))
                frames.push_back(std::move(f));
            return !frames.empty();
        },
        3000));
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

// A leg that ends just before Stop is not lost: the owner's thread does not run its event loop
// between the start and the stop (as when the UI is busy), so the leg's queued signal is still
// pending when stopTrial() hands the runner to the teardown thread; it arrives all the same, before
// what the stop's last look posts. (Robots behind a pty on their own thread, the camera's stand-in
// publishing their true poses; the engine's observer says when a leg has ended.)
TEST(HardwareRig, ALegThatEndedJustBeforeTheStopArrives) {
    const Maze maze = coopdyna::testing::corridorMaze();
    auto supervisor = oneRobotTrial();
    const std::vector<Cell> homes = supervisor->homes();
    PtyRobotSimulatorSettings simSettings;
    simSettings.timeScale = 20; // rig seconds per wall second
    simSettings.baud = 9600;
    simSettings.tickMs = 2;
    QThread simThread;
    simThread.setObjectName(QStringLiteral("robots"));
    QObject host; // the robots are made, stepped and ended on simThread
    host.moveToThread(&simThread);
    simThread.start();
    std::unique_ptr<PtyRobotSimulator> robots;
    std::mutex posesMutex;
    std::shared_ptr<LatestPoses> poses; // the running trial's, once it has started
    std::string serialPath; // under posesMutex: ThreadSanitizer does not see Qt's blocking call
    // Released once before the robots' thread first takes the mutex: ThreadSanitizer then sees
    // `poses`' construction happen before the robots' thread reads it (it does not see the
    // hand-over of Qt's blocking queued call; without this, a robot step that came before this
    // thread's first lock was reported as a race in the test).
    { const std::lock_guard lock(posesMutex); }
    QMetaObject::invokeMethod(
        &host,
        [&] {
            robots = std::make_unique<PtyRobotSimulator>(maze, homes, sim::RobotPhysics{},
                                                         simSettings, 4);
            QObject::connect(robots.get(), &PtyRobotSimulator::stepped, robots.get(), [&] {
                const std::lock_guard lock(posesMutex);
                if (poses) poses->publish(robots->truePoses());
            });
            robots->start();
            const std::lock_guard lock(posesMutex);
            serialPath = robots->serialPath();
        },
        Qt::BlockingQueuedConnection);
    // Whatever the outcome: the robots end on their thread, which then ends.
    const std::shared_ptr<void> ending(nullptr, [&](void*) {
        QMetaObject::invokeMethod(
            &host, [&] { robots.reset(); }, Qt::BlockingQueuedConnection);
        simThread.quit();
        simThread.wait();
    });
    HardwareRigSettings s;
    s.camera = QStringLiteral("http://127.0.0.1:9/none.mjpg");
    {
        const std::lock_guard lock(posesMutex);
        s.serial = QString::fromStdString(serialPath);
    }
    s.baud = simSettings.baud;
    s.displayFps = 0;
    s.controlRate = 200; // 10 Hz in rig time
    s.staleAfter = 0.25;

    HardwareRig rig(s);
    QSignalSpy legs(&rig, &HardwareRig::legEnded);
    std::atomic<int> legsOnEngine{0};
    QSemaphore legEnded;
    RigTrialRunnerSettings observer;
    // A leg has ended when the robot's trial, leg or end changes (after the cycle's update, which
    // emitted the leg).
    observer.onCycle = [&, was = std::tuple<int, Leg, bool>{1, Leg::Forward, false}](
                           const RigTrialSupervisor& sv, const auto&, const auto&) mutable {
        const RobotRun& r = sv.robots().front();
        const std::tuple<int, Leg, bool> now{r.trial, r.agent.leg(), r.finished};
        if (now == was) return;
        was = now;
        if (legsOnEngine.fetch_add(1) == 0) legEnded.release();
    };
    ASSERT_TRUE(rig.startTrial(std::move(supervisor), CameraGroundMap{}, observer).isEmpty());
    {
        const std::lock_guard lock(posesMutex);
        poses = rig.trialPoses();
    }
    // No event loop here until the stop: whatever the engine thread queues for this thread waits.
    ASSERT_TRUE(legEnded.tryAcquire(1, 60000)) << "no leg ended within a minute";
    std::atomic<int> legsAtLastLook{-1};
    QSignalSpy lookedLast(&rig, &QObject::objectNameChanged);
    rig.stopTrial([&](const RigTrialSupervisor&) {
        legsAtLastLook = legsOnEngine.load();
        QMetaObject::invokeMethod(
            &rig, [&rig] { rig.setObjectName(QStringLiteral("looked")); }, Qt::QueuedConnection);
    });
    {
        const std::lock_guard lock(posesMutex);
        poses.reset();
    }
    // The last look's post comes after every leg signal queued before it.
    ASSERT_TRUE(lookedLast.wait(10000));
    EXPECT_GE(legsAtLastLook.load(), 1);
    EXPECT_EQ(legs.count(), legsAtLastLook.load()) << "a leg that ended before the stop was lost";
    rig.waitForTeardown();
}

namespace {

// Simulated robots behind a pty, made, stepped and ended on their own thread; while `poses` is set
// (under the mutex) each step publishes their true poses into it, standing in for the camera.
class PtyRobotsOnAThread {
public:
    PtyRobotsOnAThread(const Maze& maze, const std::vector<Cell>& homes,
                       PtyRobotSimulatorSettings settings) {
        thread_.setObjectName(QStringLiteral("robots"));
        host_.moveToThread(&thread_);
        thread_.start();
        { const std::lock_guard lock(mutex_); } // see ALegThatEndedJustBeforeTheStopArrives
        QMetaObject::invokeMethod(
            &host_,
            [&] {
                robots_ = std::make_unique<PtyRobotSimulator>(maze, homes, sim::RobotPhysics{},
                                                              settings, 4);
                QObject::connect(robots_.get(), &PtyRobotSimulator::stepped, robots_.get(), [&] {
                    const std::lock_guard lock(mutex_);
                    if (poses_) poses_->publish(robots_->truePoses());
                });
                robots_->start();
                const std::lock_guard lock(mutex_);
                serialPath_ = robots_->serialPath();
            },
            Qt::BlockingQueuedConnection);
    }
    ~PtyRobotsOnAThread() {
        publishInto(nullptr);
        QMetaObject::invokeMethod(
            &host_, [&] { robots_.reset(); }, Qt::BlockingQueuedConnection);
        thread_.quit();
        thread_.wait();
    }
    QString serialPath() {
        const std::lock_guard lock(mutex_);
        return QString::fromStdString(serialPath_);
    }
    void publishInto(std::shared_ptr<LatestPoses> poses) {
        const std::lock_guard lock(mutex_);
        poses_ = std::move(poses);
    }

private:
    QThread thread_;
    QObject host_;
    std::unique_ptr<PtyRobotSimulator> robots_;
    std::mutex mutex_;
    std::shared_ptr<LatestPoses> poses_;
    std::string serialPath_;
};

// What a rig's cycle observer saw last (written on the engine thread, read by the test).
struct SeenByObserver {
    std::mutex mutex;
    long cycles = 0;
    std::optional<GroundPose> pose; // robot 1's, tracked in the last cycle
    bool linkUp = false;
    bool allStop = true;  // every command of every cycle so far was stop
    bool drove = false;   // a cycle sent a drive or a turn
    bool decided = false; // a decision was made (ticks > 0)

    RigTrialRunnerSettings observer(const HardwareRig& rig) {
        RigTrialRunnerSettings s;
        s.onCycle = [this, &rig](const RigTrialSupervisor& sv,
                                 const std::vector<std::optional<GroundPose>>& seen,
                                 const std::vector<DriveCommand>& commands) {
            const std::lock_guard lock(mutex);
            ++cycles;
            pose = seen.empty() ? std::nullopt : seen.front();
            linkUp = rig.linkUp();
            for (const DriveCommand& c : commands) {
                allStop = allStop && c == DriveCommand::stop();
                drove = drove || !(c == DriveCommand::stop());
            }
            decided = decided || sv.ticks() > 0;
        };
        return s;
    }
    void reset() {
        const std::lock_guard lock(mutex);
        cycles = 0;
        pose.reset();
        linkUp = false;
        allStop = true;
        drove = decided = false;
    }
};

} // namespace

// Issue 27: before any trial the hardware rig tracks the robots and opens its link once it is
// configured (show: maze, calibration, robots); its observer sees each robot's tracked pose in its
// home cell and the link up, with no decision and only stop commands. A trial then takes over the
// same poses and link (the port is opened once), and after the trial is stopped the robots are
// still tracked and reached: the next show sees them at once, on the same link.
TEST(HardwareRig, ShowTracksAndLinksTheRobotsBeforeAnyTrialAndTheTrialTakesThemOver) {
    const Maze maze = coopdyna::testing::corridorMaze();
    const std::vector<Cell> homes = oneRobotTrial()->homes();
    PtyRobotSimulatorSettings simSettings;
    simSettings.timeScale = 20; // rig seconds per wall second
    simSettings.baud = 9600;
    simSettings.tickMs = 2;
    PtyRobotsOnAThread robots(maze, homes, simSettings);
    HardwareRigSettings s;
    s.camera = QStringLiteral("http://127.0.0.1:9/none.mjpg");
    s.serial = robots.serialPath();
    s.baud = simSettings.baud;
    s.displayFps = 0;
    s.controlRate = 200; // 10 Hz in rig time
    s.staleAfter = 0.25;
    HardwareRig rig(s);
    QSignalSpy connected(&rig, &HardwareRig::radioConnected);
    QSignalSpy radioErrors(&rig, &HardwareRig::radioError);
    EXPECT_EQ(rig.link(), nullptr);
    EXPECT_EQ(rig.trialPoses(), nullptr);

    SeenByObserver shown;
    ASSERT_TRUE(rig.show(oneRobotTrial(), CameraGroundMap{}, shown.observer(rig)).isEmpty());
    EXPECT_FALSE(rig.trialRunning());
    const std::shared_ptr<LatestPoses> poses = rig.trialPoses();
    radio::RadioLink* const link = rig.link();
    ASSERT_TRUE(poses && link) << "show() made no poses or no link";
    robots.publishInto(poses);
    ASSERT_TRUE(QTest::qWaitFor(
        [&] {
            const std::lock_guard lock(shown.mutex);
            return shown.pose && shown.linkUp;
        },
        10000))
        << "before Start the observer never saw the robot tracked with the link up";
    {
        const std::lock_guard lock(shown.mutex);
        EXPECT_EQ(cellAtGround(shown.pose->x, shown.pose->y, maze.cellSide()), homes.front());
        EXPECT_TRUE(shown.allStop) << "a shown trial sent something other than stop";
        EXPECT_FALSE(shown.decided) << "a shown trial decided";
    }
    EXPECT_EQ(connected.count(), 1);

    // The trial takes over the poses and the link: the same objects, the port not opened again.
    SeenByObserver trial;
    ASSERT_TRUE(rig.startTrial(oneRobotTrial(), CameraGroundMap{}, trial.observer(rig)).isEmpty());
    EXPECT_TRUE(rig.trialRunning());
    EXPECT_EQ(rig.trialPoses(), poses);
    EXPECT_EQ(rig.link(), link);
    ASSERT_TRUE(QTest::qWaitFor(
        [&] {
            const std::lock_guard lock(trial.mutex);
            return trial.drove && trial.decided;
        },
        60000))
        << "the trial on the shown devices never drove";
    rig.stopTrial();
    EXPECT_FALSE(rig.trialRunning());
    EXPECT_EQ(rig.link(), link); // the link stays open after the trial

    // After the trial: still tracked and linked, so the next show sees it at once.
    shown.reset();
    ASSERT_TRUE(rig.show(oneRobotTrial(), CameraGroundMap{}, shown.observer(rig)).isEmpty());
    ASSERT_TRUE(QTest::qWaitFor(
        [&] {
            const std::lock_guard lock(shown.mutex);
            return shown.pose && shown.linkUp;
        },
        10000))
        << "after the trial the robot was no longer tracked and linked";
    EXPECT_EQ(rig.link(), link);
    EXPECT_EQ(rig.trialPoses(), poses);
    EXPECT_EQ(connected.count(), 1) << "the serial port was opened again";
    EXPECT_EQ(radioErrors.count(), 0);
    robots.publishInto(nullptr);
}

// Before Start a port that cannot be opened is reported (radioError, the port's own words), the
// shown robots' link is down, and nothing crashes; a trial on it still starts (and waits, paused,
// for the link) and stops.
TEST(HardwareRig, APortThatCannotOpenBeforeStartIsReportedAndShownDown) {
    HardwareRigSettings s;
    s.camera = QStringLiteral("http://127.0.0.1:9/none.mjpg");
    s.serial = QStringLiteral("/nonexistent/no-such-tty");
    s.displayFps = 0;
    HardwareRig rig(s);
    QSignalSpy radioErrors(&rig, &HardwareRig::radioError);
    SeenByObserver shown;
    ASSERT_TRUE(rig.show(oneRobotTrial(), CameraGroundMap{}, shown.observer(rig)).isEmpty());
    ASSERT_TRUE(radioErrors.count() > 0 || radioErrors.wait(5000));
    EXPECT_TRUE(radioErrors.front().front().toString().contains(QStringLiteral("no-such-tty")))
        << radioErrors.front().front().toString().toStdString();
    ASSERT_TRUE(QTest::qWaitFor(
        [&] {
            const std::lock_guard lock(shown.mutex);
            return shown.cycles >= 2;
        },
        5000));
    {
        const std::lock_guard lock(shown.mutex);
        EXPECT_FALSE(shown.linkUp);
        EXPECT_FALSE(shown.pose); // no camera: nothing tracked
    }
    EXPECT_FALSE(rig.linkUp());
    QSignalSpy pauses(&rig, &HardwareRig::pauseChanged);
    ASSERT_TRUE(rig.startTrial(oneRobotTrial(), CameraGroundMap{}).isEmpty());
    ASSERT_TRUE(pauses.wait(5000)); // held: no link, nothing tracked
    rig.stopTrial();
    rig.waitForTeardown();
}
