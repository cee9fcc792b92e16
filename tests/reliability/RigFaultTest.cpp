// Faults on the rig (issue 7): the radio's pty disappears and returns, a robot is lost by the tracker,
// the camera stalls, E-STOP. Real RadioLink (QSerialPort on its thread) on real ptys, the real trial
// runner on its engine thread; the pose source is fed by the test, standing in for the tracker. An
// event-loop probe on the test's (UI) thread checks that nothing blocks it for more than 50 ms.
#include "radio/PseudoTerminal.h"
#include "radio/RadioFrameCodec.h"
#include "radio/RadioLink.h"
#include "rig/LatestPoses.h"
#include "rig/RigTrialRunner.h"

#include <QElapsedTimer>
#include <QFile>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QThread>
#include <QTimer>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>
#include <iostream>
#include <memory>
#include <set>

using namespace coopdyna;
using namespace coopdyna::rig;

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

// The longest gap between two ticks of a 5 ms timer on this thread: how long the UI would freeze.
class EventLoopProbe {
public:
    EventLoopProbe() {
        QObject::connect(&timer_, &QTimer::timeout, [this] {
            maxGapMs_ = std::max(maxGapMs_, clock_.restart());
        });
        timer_.setTimerType(Qt::PreciseTimer);
        clock_.start();
        timer_.start(5);
    }
    qint64 maxGapMs() const { return maxGapMs_; }

private:
    QTimer timer_;
    QElapsedTimer clock_;
    qint64 maxGapMs_ = 0;
};

// The machine's own scheduling noise: the longest gap of a thread that only sleeps 5 ms at a time.
// On a loaded machine (2 cores, several builds) every thread sees gaps; what the UI probe may not
// see is a gap longer than 50 ms beyond this noise, which would be our code blocking it.
class SchedulingNoise {
public:
    SchedulingNoise()
        : thread_([this](std::stop_token stop) {
              auto last = std::chrono::steady_clock::now();
              while (!stop.stop_requested()) {
                  std::this_thread::sleep_for(std::chrono::milliseconds(5));
                  const auto now = std::chrono::steady_clock::now();
                  const auto gap = std::chrono::duration_cast<std::chrono::milliseconds>(now - last).count();
                  last = now;
                  if (gap > maxGapMs_) maxGapMs_ = gap;
              }
          }) {}
    qint64 maxGapMs() const { return maxGapMs_; }

private:
    std::atomic<qint64> maxGapMs_{0};
    std::jthread thread_;
};

// Decodes what reached the pty master until `done(frames)` holds or `ms` pass.
template <typename Done>
bool collect(radio::PseudoTerminal& pty, radio::RadioFrameDecoder& decoder, std::vector<radio::RadioFrame>& frames,
             int ms, Done done) {
    return QTest::qWaitFor(
        [&] {
            for (auto& f : decoder.feed(pty.readAvailable())) frames.push_back(f);
            return done(frames);
        },
        ms);
}

// Driving or turning on the spot: anything but stop.
bool anyDrive(const radio::RadioFrame& f) {
    return std::any_of(f.commands.begin(), f.commands.end(), [](const DriveCommand& c) { return !(c == DriveCommand::stop()); });
}

bool allStop(const radio::RadioFrame& f) {
    return std::all_of(f.commands.begin(), f.commands.end(), [](const DriveCommand& c) { return c == DriveCommand::stop(); });
}

// What the runner reported, in order (its signals arrive queued on this thread).
struct PauseLog {
    explicit PauseLog(RigTrialRunner& runner) {
        QObject::connect(&runner, &RigTrialRunner::pauseChanged, &context, [this](PauseCause c) { causes.push_back(c); });
        QObject::connect(&runner, &RigTrialRunner::pauseReported, &context, [this](const QString& r) { reasons << r; });
    }
    QObject context; // disconnects when the log goes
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

} // namespace

TEST(RigFault, ThePortDisappearingPausesTheTrialOnceAndItResumesWhenThePortReturns) {
    SchedulingNoise noise;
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

    RigTrialRunner runner(std::move(supervisor), poses, link, RigTrialRunnerSettings{.controlRate = 50.0, .onCycle = {}});
    PauseLog log(runner);
    const std::vector<PauseCause>& pauses = log.causes;
    runner.start();
    radio::RadioFrameDecoder decoder;
    std::vector<radio::RadioFrame> frames;
    ASSERT_TRUE(collect(*pty, decoder, frames, 3000, [](const auto& f) { return !f.empty() && anyDrive(f.back()); }));
    log.clear(); // from here on: what the fault causes (a slow start, e.g. under TSan, may pause briefly)

    pty->close(); // unplugged mid-trial
    ASSERT_TRUE(QTest::qWaitFor([&] { return count(pauses, PauseCause::LinkLost) == 1; }, 3000));
    QTest::qWait(800); // several reconnect attempts fail meanwhile: still one report of each kind
    EXPECT_EQ(count(pauses, PauseCause::LinkLost), 1);
    EXPECT_EQ(static_cast<int>(pauses.size()), 1);
    EXPECT_EQ(errors.count(), 1);
    EXPECT_EQ(log.reasons, QStringList{"radio link lost"});

    auto again = std::make_unique<radio::PseudoTerminal>(); // plugged back in under the same name
    ASSERT_TRUE(QFile::remove(alias));
    ASSERT_TRUE(QFile::link(QString::fromStdString(again->slavePath()), alias));
    ASSERT_TRUE(QTest::qWaitFor([&] { return static_cast<int>(pauses.size()) == 2; }, 3000));
    EXPECT_EQ(pauses.at(1), PauseCause::None);
    EXPECT_EQ(connected.count(), 2);
    radio::RadioFrameDecoder decoder2;
    frames.clear();
    EXPECT_TRUE(collect(*again, decoder2, frames, 3000, [](const auto& f) { return !f.empty() && anyDrive(f.back()); }))
        << "the trial drives again on the new port";
    EXPECT_EQ(errors.count(), 1);
    EXPECT_LT(probe.maxGapMs(), 50 + noise.maxGapMs()) << "scheduling noise " << noise.maxGapMs() << " ms";
}

TEST(RigFault, ARobotLostForHalfASecondStopsTheRobotsAndPausesTheTrialNamingIt) {
    SchedulingNoise noise;
    EventLoopProbe probe;
    const Maze maze = floor2x4();
    auto supervisor = supervisorFor(maze, 2);
    const std::vector<Cell> homes = supervisor->homes();
    LatestPoses poses(2, 0.5);
    PosePublisher tracker(poses, homes, maze.cellSide());
    radio::PseudoTerminal pty;
    radio::RadioLink link(linkSettings(QString::fromStdString(pty.slavePath()), 2, 9600));
    QSignalSpy connected(&link, &radio::RadioLink::connected);
    link.connectToPort();
    ASSERT_TRUE(connected.wait(3000));
    RigTrialRunner runner(std::move(supervisor), poses, link, RigTrialRunnerSettings{.controlRate = 50.0, .onCycle = {}});
    PauseLog log(runner);
    const std::vector<PauseCause>& pauses = log.causes;
    runner.start();
    radio::RadioFrameDecoder decoder;
    std::vector<radio::RadioFrame> frames;
    ASSERT_TRUE(collect(pty, decoder, frames, 3000, [](const auto& f) { return !f.empty() && anyDrive(f.back()); }));
    log.clear();

    QElapsedTimer lost;
    tracker.hide(1);
    lost.start();
    ASSERT_TRUE(QTest::qWaitFor([&] { return static_cast<int>(pauses.size()) == 1; }, 3000));
    const qint64 pausedAfterMs = lost.elapsed();
    EXPECT_EQ(pauses.at(0), PauseCause::TrackingLost);
    EXPECT_GE(pausedAfterMs, 450); // not before the 0.5 s of grace...
    EXPECT_LE(pausedAfterMs, 800); // ...and soon after (one 20 ms control cycle plus the queues)
    EXPECT_EQ(log.reasons, QStringList{"tracking lost: robot 2"});
    frames.clear();
    EXPECT_TRUE(collect(pty, decoder, frames, 500, [](const auto& f) { return f.size() >= 3 && allStop(f.back()); }))
        << "every robot gets stop while the trial is paused";
    QTest::qWait(300);
    EXPECT_EQ(static_cast<int>(pauses.size()), 1) << "reported once";

    tracker.show(1);
    ASSERT_TRUE(QTest::qWaitFor([&] { return static_cast<int>(pauses.size()) == 2; }, 3000));
    EXPECT_EQ(pauses.at(1), PauseCause::None);
    EXPECT_LT(probe.maxGapMs(), 50 + noise.maxGapMs()) << "scheduling noise " << noise.maxGapMs() << " ms";
}

TEST(RigFault, ACameraStreamThatStallsPausesTheTrialNamingEveryRobotAndResumes) {
    SchedulingNoise noise;
    EventLoopProbe probe;
    const Maze maze = floor2x4();
    auto supervisor = supervisorFor(maze, 2);
    const std::vector<Cell> homes = supervisor->homes();
    LatestPoses poses(2, 0.5);
    PosePublisher tracker(poses, homes, maze.cellSide());
    radio::PseudoTerminal pty;
    radio::RadioLink link(linkSettings(QString::fromStdString(pty.slavePath()), 2, 9600));
    QSignalSpy connected(&link, &radio::RadioLink::connected);
    link.connectToPort();
    ASSERT_TRUE(connected.wait(3000));
    RigTrialRunner runner(std::move(supervisor), poses, link, RigTrialRunnerSettings{.controlRate = 50.0, .onCycle = {}});
    PauseLog log(runner);
    const std::vector<PauseCause>& pauses = log.causes;
    runner.start();
    radio::RadioFrameDecoder decoder;
    std::vector<radio::RadioFrame> frames;
    ASSERT_TRUE(collect(pty, decoder, frames, 3000, [](const auto& f) { return !f.empty() && anyDrive(f.back()); }));
    log.clear();

    tracker.stall();
    ASSERT_TRUE(QTest::qWaitFor([&] { return static_cast<int>(pauses.size()) == 1; }, 3000));
    EXPECT_EQ(pauses.at(0), PauseCause::TrackingLost);
    EXPECT_EQ(log.reasons, QStringList{"tracking lost: robots 1, 2"});
    frames.clear();
    EXPECT_TRUE(collect(pty, decoder, frames, 500, [](const auto& f) { return f.size() >= 3 && allStop(f.back()); }));
    tracker.resume();
    ASSERT_TRUE(QTest::qWaitFor([&] { return static_cast<int>(pauses.size()) == 2; }, 3000));
    EXPECT_EQ(pauses.at(1), PauseCause::None);
    frames.clear();
    EXPECT_TRUE(collect(pty, decoder, frames, 3000, [](const auto& f) { return !f.empty() && anyDrive(f.back()); }));
    EXPECT_LT(probe.maxGapMs(), 50 + noise.maxGapMs()) << "scheduling noise " << noise.maxGapMs() << " ms";
}

// E-STOP at the paper's 1200 bps: a 1-robot frame is 3 bytes, 25 ms on the air. The stop frame
// must be on the wire (readable at the pty master) within one frame time of the call, measured
// over several engagements at different phases of the pacer.
TEST(RigFault, EmergencyStopIsOnTheWireWithinOneFrameTime) {
    SchedulingNoise noise;
    radio::PseudoTerminal pty;
    constexpr int baud = 1200;
    radio::RadioLink link(linkSettings(QString::fromStdString(pty.slavePath()), 1, baud));
    QSignalSpy connected(&link, &radio::RadioLink::connected);
    link.connectToPort();
    ASSERT_TRUE(connected.wait(3000));
    const double frameMs = radio::frameSize(1) * 10.0 * 1000.0 / baud;
    radio::RadioFrameDecoder decoder;
    std::vector<qint64> latenciesUs;
    for (int i = 0; i < 8; ++i) {
        link.setEmergencyStop(false);
        link.setCommands({{true, 0.1}});
        std::vector<radio::RadioFrame> frames;
        ASSERT_TRUE(collect(pty, decoder, frames, 2000, [](const auto& f) { return !f.empty() && anyDrive(f.back()); }));
        QTest::qWait(3 + 7 * i % 23); // a different phase of the pacer each time
        static_cast<void>(pty.readAvailable()); // frames in flight before the stop do not count
        decoder = radio::RadioFrameDecoder();
        QElapsedTimer clock;
        clock.start();
        link.setEmergencyStop(true);
        bool stopped = false;
        while (!stopped && clock.elapsed() < 1000) {
            for (const auto& f : decoder.feed(pty.readAvailable())) stopped = stopped || allStop(f);
            if (!stopped) QThread::usleep(200);
        }
        ASSERT_TRUE(stopped);
        latenciesUs.push_back(clock.nsecsElapsed() / 1000);
    }
    std::sort(latenciesUs.begin(), latenciesUs.end());
    std::cout << "[ measure  ] E-STOP to stop frame on the pty, " << baud << " bps, frame " << frameMs
              << " ms: median " << latenciesUs[latenciesUs.size() / 2] / 1000.0 << " ms, max "
              << latenciesUs.back() / 1000.0 << " ms (scheduling noise " << noise.maxGapMs() << " ms)\n";
    // The frame in flight keeps the air (a UART cannot take bytes back): the stop frame follows it,
    // so the bound is one frame time, plus the pacer's 2 ms poll and thread wake-ups (and, on a
    // loaded machine, the scheduling noise every thread sees).
    EXPECT_LE(latenciesUs[latenciesUs.size() / 2] / 1000.0, frameMs);
    EXPECT_LE(latenciesUs.back() / 1000.0, frameMs + 10.0 + static_cast<double>(noise.maxGapMs()));
}
