// Faults on the rig (issue 7): the radio's pty disappears and returns, a robot is lost by the
// tracker, the camera stalls, E-STOP. Real RadioLink (QSerialPort on its thread) on real ptys, the
// real trial runner on its engine thread; the pose source is fed by the test, standing in for the
// tracker. An event-loop probe on the test's (UI) thread checks that nothing blocks it for more
// than 50 ms.
#include "radio/PseudoTerminal.h"
#include "radio/RadioFrameCodec.h"
#include "radio/RadioLink.h"
#include "rig/LatestPoses.h"
#include "rig/MjpegServer.h"
#include "rig/RigTrialRunner.h"
#include "support/EventLoopProbe.h"
#include "vision/MarkerTracker.h"
#include "vision/SimulatedCamera.h"
#include "vision/VideoCaptureSource.h"

#include <QElapsedTimer>
#include <QFile>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QThread>
#include <QTimer>
#include <algorithm>
#include <chrono>
#include <gtest/gtest.h>
#include <iostream>
#include <memory>
#include <mutex>
#include <poll.h>
#include <set>
#include <span>
#include <thread>
#include <unistd.h>
#include <utility>

using namespace coopdyna;
using namespace coopdyna::rig;
using coopdyna::testing::EventLoopProbe;
using coopdyna::testing::waitInEventLoop;
using coopdyna::testing::waitMs;

namespace {

// Open 2x4 floor, homes in column 0, goal in the far corner: robots at home always have a cell to
// drive to, and as the test holds their poses still, they keep driving until a fault pauses them.
Maze floor2x4() {
    Maze m(2, 4, 0.25);
    m.setMarkedHome(1, Cell{0, 0});
    m.setMarkedHome(2, Cell{1, 0});
    m.setGoal({0, 3});
    return m;
}

std::unique_ptr<RigTrialSupervisor> supervisorFor(const Maze& maze, int robots) {
    ExperimentConfig config;
    config.mode = ExperimentMode::Cooperative;
    config.robots = robots;
    config.trials = 1;
    return std::make_unique<RigTrialSupervisor>(maze, config, ControllerParameters{}, 1);
}

radio::RadioLinkSettings linkSettings(const QString& port, int robots, int baud) {
    radio::RadioLinkSettings s;
    s.portName = port;
    s.robots = robots;
    s.baud = baud;
    s.reconnectMinMs = 50;
    s.reconnectMaxMs = 200;
    return s;
}

// The tracker's stand-in: publishes the robots at their homes every 20 ms, except hidden robots;
// `stall()` stops it altogether, like a camera stream that ends.
class PosePublisher {
public:
    PosePublisher(LatestPoses& poses, std::vector<Cell> cells, double side)
        : poses_(poses), cells_(std::move(cells)), side_(side) {
        QObject::connect(&timer_, &QTimer::timeout, [this] { publish(); });
        publish();
        timer_.start(20);
    }
    void hide(int robot) { hidden_.insert(robot); }
    void show(int robot) { hidden_.erase(robot); }
    void stall() { timer_.stop(); }
    void resume() { timer_.start(20); }

private:
    void publish() {
        std::vector<std::optional<GroundPose>> out(cells_.size());
        for (std::size_t r = 0; r < cells_.size(); ++r)
            if (!hidden_.count(static_cast<int>(r))) out[r] = cellCentre(cells_[r], side_);
        poses_.publish(out);
    }
    LatestPoses& poses_;
    std::vector<Cell> cells_;
    double side_;
    std::set<int> hidden_;
    QTimer timer_;
};

// The robots' side of a pty, read on its own thread; every decoded frame carries the time its
// bytes were read. Not on the test's (UI) thread: a tty read with nothing to read waits for the
// kernel's tty worker (n_tty_read -> tty_buffer_flush_work), even non-blocking, and on a loaded
// machine that worker may not run for hundreds of ms. Read on the UI thread, that stalled the
// event loop up to 0.94 s (the probe's watchdog saw the thread in read(2), wchan __flush_work):
// the test's doing, not the program's. Here only the reader thread waits.
class PtyReader {
public:
    struct Stamped {
        radio::RadioFrame frame;
        std::chrono::steady_clock::time_point at;
    };
    explicit PtyReader(const radio::PseudoTerminal& pty)
        : thread_([this, fd = pty.masterFd()](std::stop_token stop) { run(fd, stop); }) {}
    // The frames decoded since the last call.
    std::vector<Stamped> take() {
        const std::lock_guard lock(mutex_);
        return std::exchange(frames_, {});
    }

private:
    void run(int fd, const std::stop_token& stop) {
        radio::RadioFrameDecoder decoder;
        std::uint8_t buf[4096];
        while (!stop.stop_requested()) {
            pollfd p{fd, POLLIN, 0};
            if (::poll(&p, 1, 5) <= 0) continue;
            if (!(p.revents & POLLIN)) { // the slave is not open (between reconnects): no spin
                std::this_thread::sleep_for(std::chrono::milliseconds(5));
                continue;
            }
            const ssize_t n = ::read(fd, buf, sizeof buf); // poll said readable: this read has data
            const auto at = std::chrono::steady_clock::now();
            if (n <= 0) continue;
            const auto frames =
                decoder.feed(std::span<const std::uint8_t>(buf, static_cast<std::size_t>(n)));
            const std::lock_guard lock(mutex_);
            for (const auto& f : frames)
                frames_.push_back({f, at});
        }
    }
    std::mutex mutex_;
    std::vector<Stamped> frames_;
    std::jthread thread_; // last: stopped and joined before the buffer goes
};

// Collects the reader's frames until `done(frames)` holds or `ms` pass.
template <typename Done>
bool collect(PtyReader& reader, std::vector<radio::RadioFrame>& frames, int ms, Done done) {
    return waitInEventLoop(
        [&] {
            for (auto& s : reader.take())
                frames.push_back(s.frame);
            return done(frames);
        },
        ms);
}

// How long a frame written to a pty may take to be readable at its master: the pty's kernel worker
// (flush_to_ldisc) waited up to 0.65 s for a CPU under load. What the waits below assert is which
// frames are sent; how fast the stop goes out is the E-STOP test's (measured at the write).
constexpr int kDeliveryMs = 3000;

// Driving or turning on the spot: anything but stop.
bool anyDrive(const radio::RadioFrame& f) {
    return std::any_of(f.commands.begin(), f.commands.end(),
                       [](const DriveCommand& c) { return !(c == DriveCommand::stop()); });
}

bool allStop(const radio::RadioFrame& f) {
    return std::all_of(f.commands.begin(), f.commands.end(),
                       [](const DriveCommand& c) { return c == DriveCommand::stop(); });
}

// What the runner reported, in order (its signals arrive queued on this thread).
struct PauseLog {
    explicit PauseLog(RigTrialRunner& runner) {
        QObject::connect(&runner, &RigTrialRunner::pauseChanged, &context,
                         [this](PauseCause c) { causes.push_back(c); });
        QObject::connect(&runner, &RigTrialRunner::pauseReported, &context,
                         [this](const QString& r) { reasons << r; });
    }
    QObject context; // disconnects when the log goes
    // n changes, each with its reason: the two signals arrive as two queued events, and a wait
    // that looks between them must not see half of a change.
    bool has(std::size_t n) const {
        return causes.size() == n && static_cast<std::size_t>(reasons.size()) == n;
    }
    void clear() {
        causes.clear();
        reasons.clear();
    }
    std::vector<PauseCause> causes;
    QStringList reasons;
};

long count(const std::vector<PauseCause>& causes, PauseCause cause) {
    return std::count(causes.begin(), causes.end(), cause);
}

// The 2x4 floor with two robots, the tracker's stand-in publishing them at home, and a real
// RigTrialRunner and RadioLink on a pty: the set-up of the tests of lost robots and stalled frames.
struct DrivingRig {
    // Connects the link, starts the runner and waits until the robots drive; the pause log is
    // empty then (the start-up pause is not the fault).
    bool startDriving() {
        QSignalSpy connected(&link, &radio::RadioLink::connected);
        link.connectToPort();
        if (!connected.wait(3000)) return false;
        runner = std::make_unique<RigTrialRunner>(
            supervisorFor(maze, 2), poses, link,
            RigTrialRunnerSettings{.controlRate = 50.0, .onCycle = {}});
        log = std::make_unique<PauseLog>(*runner);
        runner->start();
        reader = std::make_unique<PtyReader>(pty);
        std::vector<radio::RadioFrame> frames;
        if (!collect(*reader, frames, 3000,
                     [](const auto& f) { return !f.empty() && anyDrive(f.back()); }))
            return false;
        log->clear();
        return true;
    }

    const Maze maze = floor2x4();
    LatestPoses poses{2, 0.5};
    PosePublisher tracker{poses, robotHomes(maze, 2), maze.cellSide()};
    radio::PseudoTerminal pty;
    radio::RadioLink link{linkSettings(QString::fromStdString(pty.slavePath()), 2, 9600)};
    std::unique_ptr<RigTrialRunner> runner;
    std::unique_ptr<PauseLog> log;
    std::unique_ptr<PtyReader> reader; // last: it reads until the end of the test
};

} // namespace

TEST(RigFault, ThePortDisappearingPausesTheTrialOnceAndItResumesWhenThePortReturns) {
    EventLoopProbe probe;
    const Maze maze = floor2x4();
    auto supervisor = supervisorFor(maze, 1);
    const std::vector<Cell> homes = supervisor->homes();
    LatestPoses poses(1, 0.5);
    PosePublisher tracker(poses, homes, maze.cellSide());

    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString alias = dir.filePath("radio"); // a stable name for the port, like a udev symlink
    auto pty = std::make_unique<radio::PseudoTerminal>();
    ASSERT_TRUE(QFile::link(QString::fromStdString(pty->slavePath()), alias));
    radio::RadioLink link(linkSettings(alias, 1, 9600));
    QSignalSpy connected(&link, &radio::RadioLink::connected);
    QSignalSpy errors(&link, &radio::RadioLink::errorOccurred);
    link.connectToPort();
    ASSERT_TRUE(connected.wait(3000));

    RigTrialRunner runner(std::move(supervisor), poses, link,
                          RigTrialRunnerSettings{.controlRate = 50.0, .onCycle = {}});
    PauseLog log(runner);
    const std::vector<PauseCause>& pauses = log.causes;
    runner.start();
    auto reader = std::make_unique<PtyReader>(*pty);
    std::vector<radio::RadioFrame> frames;
    ASSERT_TRUE(collect(*reader, frames, 3000,
                        [](const auto& f) { return !f.empty() && anyDrive(f.back()); }));
    log.clear(); // from here on: what the fault causes (a slow start, e.g. under TSan, may pause
                 // briefly)

    // Unplugged mid-trial: the device and its name go away together, as udev removes the node and
    // its symlinks. The name goes first: a link left pointing at the dead /dev/pts/N made the
    // worker reconnect to whatever pty got number N next (pty numbers are recycled system-wide:
    // another process's, or the test's own new one before the swap), then lose that one too —
    // the double pause of issue 7.
    ASSERT_TRUE(QFile::remove(alias));
    reader.reset(); // before its descriptor goes
    pty->close();
    ASSERT_TRUE(waitInEventLoop([&] { return log.has(1); }, 3000));
    waitMs(800); // several reconnect attempts fail meanwhile: still one report of each kind
    EXPECT_EQ(count(pauses, PauseCause::LinkLost), 1);
    EXPECT_EQ(static_cast<int>(pauses.size()), 1);
    ASSERT_EQ(errors.count(), 1);
    EXPECT_TRUE(
        errors.at(0).at(0).toString().startsWith("radio: " + alias + ": the port went away"))
        << errors.at(0).at(0).toString().toStdString();
    EXPECT_EQ(log.reasons.join(" | ").toStdString(), QString("radio link lost").toStdString());

    // Plugged back in under the same name: the device is ready before its name appears (symlink(2)
    // creates the name atomically), so every attempt finds either no port or the new one.
    auto again = std::make_unique<radio::PseudoTerminal>();
    ASSERT_TRUE(QFile::link(QString::fromStdString(again->slavePath()), alias));
    ASSERT_TRUE(waitInEventLoop([&] { return log.has(2); }, 3000));
    EXPECT_EQ(pauses.at(1), PauseCause::None);
    EXPECT_EQ(connected.count(), 2);
    PtyReader reader2(*again);
    frames.clear();
    EXPECT_TRUE(collect(reader2, frames, 3000, [](const auto& f) {
        return !f.empty() && anyDrive(f.back());
    })) << "the trial drives again on the new port";
    EXPECT_EQ(errors.count(), 1);
    std::cout << "[ measure  ] " << probe.summary() << "\n";
    EXPECT_LT(probe.maxHeldMs(), coopdyna::testing::kUiHeldLimitMs) << probe.summary();
}

TEST(RigFault, ARobotLostForHalfASecondStopsTheRobotsAndPausesTheTrialNamingIt) {
    EventLoopProbe probe;
    DrivingRig rig;
    ASSERT_TRUE(rig.startDriving());
    PosePublisher& tracker = rig.tracker;
    PauseLog& log = *rig.log;
    PtyReader& reader = *rig.reader;
    std::vector<radio::RadioFrame> frames;
    const std::vector<PauseCause>& pauses = log.causes;

    QElapsedTimer lost;
    tracker.hide(1);
    lost.start();
    ASSERT_TRUE(waitInEventLoop([&] { return log.has(1); }, 3000));
    const qint64 pausedAfterMs = lost.elapsed();
    EXPECT_EQ(pauses.at(0), PauseCause::TrackingLost);
    EXPECT_GE(pausedAfterMs, 450); // not before the 0.5 s of grace...
    EXPECT_LE(pausedAfterMs, 800); // ...and soon after (one 20 ms control cycle plus the queues)
    EXPECT_EQ(log.reasons.join(" | ").toStdString(),
              QString("tracking lost: robot 2").toStdString());
    frames.clear();
    EXPECT_TRUE(collect(reader, frames, kDeliveryMs, [](const auto& f) {
        return f.size() >= 3 && allStop(f.back());
    })) << "every robot gets stop while the trial is paused";
    waitMs(300);
    EXPECT_EQ(static_cast<int>(pauses.size()), 1) << "reported once";

    tracker.show(1);
    ASSERT_TRUE(waitInEventLoop([&] { return log.has(2); }, 3000));
    EXPECT_EQ(pauses.at(1), PauseCause::None);
    std::cout << "[ measure  ] " << probe.summary() << "\n";
    EXPECT_LT(probe.maxHeldMs(), coopdyna::testing::kUiHeldLimitMs) << probe.summary();
}

// The pause's text follows the fault while it lasts: robot 2 is lost while the frames still come
// (the pause names it alone), then the camera stops too. The pause does not change (one
// TrackingLost), but its text is reported again, naming both robots and the camera, so the
// operator (and events.log) learns that the camera is gone, not only that a robot was missed.
TEST(RigFault, ALostRobotsPauseIsReportedAgainNamingTheCameraWhenItsFramesStop) {
    DrivingRig rig;
    ASSERT_TRUE(rig.startDriving());
    PosePublisher& tracker = rig.tracker;
    PauseLog& log = *rig.log;

    tracker.hide(1);
    ASSERT_TRUE(waitInEventLoop([&] { return log.has(1); }, 3000));
    EXPECT_EQ(log.causes.at(0), PauseCause::TrackingLost);
    EXPECT_EQ(log.reasons.join(" | ").toStdString(), "tracking lost: robot 2");
    tracker.stall();
    ASSERT_TRUE(waitInEventLoop([&] { return log.reasons.size() >= 2; }, 3000))
        << log.reasons.join(" | ").toStdString();
    EXPECT_EQ(log.causes.size(), 1u) << "still the one pause";
    EXPECT_EQ(log.reasons.last().toStdString(),
              "tracking lost: robots 1, 2 (camera: no frame for more than 0.5 s)")
        << log.reasons.join(" | ").toStdString();
    tracker.show(1);
    tracker.resume();
    ASSERT_TRUE(waitInEventLoop([&] { return log.causes.size() == 2; }, 3000));
    EXPECT_EQ(log.causes.at(1), PauseCause::None);
}

TEST(RigFault, ACameraStreamThatStallsPausesTheTrialNamingTheCameraAndEveryRobotAndResumes) {
    EventLoopProbe probe;
    DrivingRig rig;
    ASSERT_TRUE(rig.startDriving());
    PosePublisher& tracker = rig.tracker;
    PauseLog& log = *rig.log;
    PtyReader& reader = *rig.reader;
    std::vector<radio::RadioFrame> frames;
    const std::vector<PauseCause>& pauses = log.causes;

    tracker.stall();
    ASSERT_TRUE(waitInEventLoop([&] { return log.has(1); }, 3000));
    EXPECT_EQ(pauses.at(0), PauseCause::TrackingLost);
    // No frame at all: the camera is named, not only the robots (LatestPoses::fault()).
    EXPECT_EQ(
        log.reasons.join(" | ").toStdString(),
        QString("tracking lost: robots 1, 2 (camera: no frame for more than 0.5 s)").toStdString());
    frames.clear();
    EXPECT_TRUE(collect(reader, frames, kDeliveryMs,
                        [](const auto& f) { return f.size() >= 3 && allStop(f.back()); }));
    tracker.resume();
    ASSERT_TRUE(waitInEventLoop([&] { return log.has(2); }, 3000));
    EXPECT_EQ(pauses.at(1), PauseCause::None);
    frames.clear();
    EXPECT_TRUE(collect(reader, frames, 3000,
                        [](const auto& f) { return !f.empty() && anyDrive(f.back()); }));
    std::cout << "[ measure  ] " << probe.summary() << "\n";
    EXPECT_LT(probe.maxHeldMs(), coopdyna::testing::kUiHeldLimitMs) << probe.summary();
}

// The camera through the real capture path: cv::VideoCapture reads MJPEG over HTTP from the
// MjpegServer that coopdyna-robotsim serves, the MarkerTracker runs on this (UI) thread and feeds
// LatestPoses, as in `coopdyna-cli run --rig hardware`; real RigTrialRunner and RadioLink on a pty.
// (a) The stream stalls (the server keeps the connection and sends nothing) and comes back within
// the capture's 3 s read timeout: pause naming the camera, stop frames, resume on the same
// connection. (b) The stream ends (the server closes): the capture reports it, the pause names it,
// the server returns on the same port, the capture reopens it (backoff) and the trial resumes.
TEST(RigFault, AnMjpegStreamThatStallsOrEndsPausesTheTrialNamingTheCameraAndItResumes) {
    EventLoopProbe probe;
    const Maze maze = floor2x4();
    auto supervisor = supervisorFor(maze, 1);
    const std::vector<Cell> homes = supervisor->homes();
    RobotMarkerConfig markers = defaultRobotMarkerConfig();
    markers.robots.resize(1);
    SimulatedCameraOptions options;
    options.width = 640;
    options.height = 480;
    const SimulatedCamera scene(maze, markers, options);
    const cv::Mat image = scene.render({cellCentre(homes[0], maze.cellSide())}, 0.0);
    MarkerTracker tracker(scene.markers(), scene.homography());

    auto server = std::make_unique<MjpegServer>();
    ASSERT_TRUE(server->listen(0)) << server->errorString().toStdString();
    const quint16 port = server->port();
    QTimer frames25Hz;
    QObject::connect(&frames25Hz, &QTimer::timeout, [&] {
        if (server) server->publish(image);
    });
    frames25Hz.start(40);

    LatestPoses poses(1, 0.5);
    CaptureSettings capture;
    const QString url = QStringLiteral("http://127.0.0.1:%1/stream.mjpg").arg(port);
    capture.source = parseVideoSource(url);
    capture.reopenInitialMs = 100;
    capture.reopenMaxMs = 400;
    VideoCaptureSource camera(capture);
    QStringList cameraErrors;
    QObject::connect(&camera, &FrameSource::frameReady, &camera, [&](const VideoFrame& frame) {
        std::vector<std::optional<GroundPose>> seen;
        for (const RobotObservation& o : tracker.track(frame.image, frame.timeS))
            seen.push_back(o.found ? std::optional<GroundPose>(o.pose) : std::nullopt);
        poses.publish(seen);
    });
    QObject::connect(&camera, &FrameSource::error, &camera, [&](const QString& message) {
        cameraErrors << message;
        poses.reportCameraError(message.toStdString());
    });

    radio::PseudoTerminal pty;
    radio::RadioLink link(linkSettings(QString::fromStdString(pty.slavePath()), 1, 9600));
    QSignalSpy connected(&link, &radio::RadioLink::connected);
    link.connectToPort();
    ASSERT_TRUE(connected.wait(3000));
    PtyReader reader(pty);
    RigTrialRunner runner(std::move(supervisor), poses, link,
                          RigTrialRunnerSettings{.controlRate = 50.0, .onCycle = {}});
    PauseLog log(runner);
    camera.start();
    runner.start();
    std::vector<radio::RadioFrame> frames;
    const auto driving = [](const auto& f) { return !f.empty() && anyDrive(f.back()); };
    const auto stopped = [](const auto& f) { return f.size() >= 3 && allStop(f.back()); };
    ASSERT_TRUE(collect(reader, frames, 8000, driving))
        << "the robot is tracked through the stream and driven";
    log.clear(); // the start-up pause (no frame yet) is not the fault

    // (a) Stall.
    frames25Hz.stop();
    QElapsedTimer stall;
    stall.start();
    ASSERT_TRUE(waitInEventLoop([&] { return log.has(1); }, 3000));
    EXPECT_GE(stall.elapsed(), 450);
    EXPECT_EQ(log.causes.at(0), PauseCause::TrackingLost);
    EXPECT_EQ(
        log.reasons.join(" | ").toStdString(),
        QString("tracking lost: robot 1 (camera: no frame for more than 0.5 s)").toStdString());
    frames.clear();
    waitMs(static_cast<int>(
        std::max<qint64>(0, 1200 - stall.elapsed()))); // 1.2 s: < the 3 s read timeout
    frames25Hz.start(40);
    EXPECT_TRUE(collect(reader, frames, kDeliveryMs, [](const auto& f) {
        return std::count_if(f.begin(), f.end(), [](const auto& x) { return allStop(x); }) >= 3;
    })) << "stop frames while the stream stalled";
    ASSERT_TRUE(waitInEventLoop([&] { return log.has(2); }, 3000));
    EXPECT_EQ(log.causes.at(1), PauseCause::None);
    EXPECT_TRUE(cameraErrors.isEmpty())
        << "a short stall is not a lost connection: " << cameraErrors.join("; ").toStdString();
    frames.clear();
    EXPECT_TRUE(collect(reader, frames, 3000, driving)) << "driven again after the stall";
    log.clear();

    // (b) End: the server closes every connection and stops listening.
    server.reset();
    ASSERT_TRUE(waitInEventLoop([&] { return log.has(1); }, 4000));
    EXPECT_EQ(log.causes.at(0), PauseCause::TrackingLost);
    ASSERT_FALSE(cameraErrors.isEmpty());
    EXPECT_TRUE(cameraErrors.front().contains("the stream stopped"))
        << cameraErrors.front().toStdString();
    EXPECT_EQ(
        log.reasons.join(" | ").toStdString(),
        QString("tracking lost: robot 1 (camera: " + cameraErrors.front() + ")").toStdString());
    frames.clear();
    EXPECT_TRUE(collect(reader, frames, kDeliveryMs, stopped))
        << "stop frames while the stream is gone";
    waitMs(600); // a few reopen attempts are refused meanwhile: still one report
    EXPECT_EQ(cameraErrors.size(), 1) << cameraErrors.join("; ").toStdString();
    EXPECT_EQ(log.causes.size(), 1u);
    server = std::make_unique<MjpegServer>();
    ASSERT_TRUE(server->listen(port))
        << "the camera comes back on its address: " << server->errorString().toStdString();
    ASSERT_TRUE(waitInEventLoop([&] { return log.has(2); }, 8000));
    EXPECT_EQ(log.causes.at(1), PauseCause::None);
    frames.clear();
    EXPECT_TRUE(collect(reader, frames, 3000, driving)) << "driven again on the reopened stream";
    camera.stop();
    std::cout << "[ measure  ] " << probe.summary() << "\n";
    EXPECT_LT(probe.maxHeldMs(), coopdyna::testing::kUiHeldLimitMs) << probe.summary();
}

// E-STOP at the paper's 1200 bps (issue 7): a 1-robot frame is 3 bytes, 25 ms on the air. The
// first frame the radio thread writes after the engagement reaches it is the stop frame: the frame
// in flight keeps the air (a UART cannot take bytes back), nothing else goes before the stop, and
// the pacer writes the next frame as soon as the one in flight has had its airtime (asserted in
// RadioWorkerPty.PacesTheLinkToBaudOverTen). So the stop is on the wire within one frame time plus
// the pacer's 2 ms poll of the engagement reaching the radio thread. How long that takes on a
// machine is a speed target, measured by `coopdyna-cli bench estop` (docs/performance-rig.md), not
// bounded here: a time bound failed under AddressSanitizer on a loaded machine.
//
// Asserted on the frames read at the pty master, counted from the first byte of the connection:
// the engagement's stream offset (RadioLink::emergencyStopEngagedAtByte()) names the frame that
// must be the stop; the one before it drives, the ones after it stop. 30 engagements at different
// phases of the pacer (mid-frame or between frames).
TEST(RigFault, EmergencyStopIsTheFirstFrameWrittenAfterTheEngagement) {
    radio::PseudoTerminal pty;
    radio::RadioLink link(linkSettings(QString::fromStdString(pty.slavePath()), 1, 1200));
    QSignalSpy connected(&link, &radio::RadioLink::connected);
    link.connectToPort();
    ASSERT_TRUE(connected.wait(3000));
    PtyReader reader(pty);
    const auto frameBytes = static_cast<long long>(radio::frameSize(1));
    std::vector<radio::RadioFrame> stream; // every frame written, in order
    for (int i = 0; i < 30; ++i) {
        link.setEmergencyStop(false);
        link.setCommands({{true, 0.1}});
        ASSERT_TRUE(collect(reader, stream, kDeliveryMs,
                            [](const auto& f) { return !f.empty() && anyDrive(f.back()); }))
            << "driven after release " << i;
        waitMs(3 + 7 * i % 23); // a different phase of the pacer each time
        const auto engaged = std::chrono::steady_clock::now();
        link.setEmergencyStop(true);
        ASSERT_TRUE(waitInEventLoop(
            [&] {
                const auto at = link.emergencyStopWrittenAt();
                return at && *at >= engaged;
            },
            kDeliveryMs))
            << "engagement " << i << ": the stop frame is written";
        const std::optional<long long> offset = link.emergencyStopEngagedAtByte();
        ASSERT_TRUE(offset);
        ASSERT_EQ(*offset % frameBytes, 0) << "the pacer writes whole frames";
        const auto k = static_cast<std::size_t>(*offset / frameBytes);
        ASSERT_GE(k, 1u);
        ASSERT_TRUE(
            collect(reader, stream, kDeliveryMs, [k](const auto& f) { return f.size() >= k + 3; }))
            << "engagement " << i << ": " << stream.size() << " frames read, " << k + 3
            << " written";
        EXPECT_TRUE(anyDrive(stream[k - 1]))
            << "engagement " << i << ": the last frame before it drives";
        EXPECT_TRUE(allStop(stream[k]))
            << "engagement " << i << ": the first frame after it is the stop";
        EXPECT_TRUE(allStop(stream[k + 1]) && allStop(stream[k + 2]))
            << "engagement " << i << ": stop frames follow until released";
    }
}
