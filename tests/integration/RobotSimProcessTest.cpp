#include "files/SessionEventLog.h"
#include "radio/RadioLink.h"
#include "support/CliProcess.h"

#include <QElapsedTimer>
#include <QFile>
#include <QProcess>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <algorithm>
#include <cmath>
#include <csignal>
#include <gtest/gtest.h>
#include <iostream>
#include <optional>
#include <set>
#include <sys/types.h>

using namespace coopdyna;

namespace {

// The events coopdyna-cli run logged ("rig: paused cause=tracking-lost | ..."), as
// files/SessionEventLog.h parses events.log's; other "rig: " lines are not events.
std::vector<SessionEvent> rigEvents(const QByteArray& err) {
    std::vector<SessionEvent> events;
    for (const QByteArray& line : err.split('\n'))
        if (line.startsWith("rig: "))
            if (std::optional<SessionEvent> e = parseSessionEvent(QString::fromUtf8(line.mid(5))))
                events.push_back(std::move(*e));
    return events;
}

struct PoseLine {
    double time = 0;
    int robot = 0;
    double x = 0, y = 0, heading = 0;
};

// The simulator process and its stdout, line by line.
class RobotSim {
public:
    explicit RobotSim(const QStringList& extra) {
        process_.start(
            COOPDYNA_ROBOTSIM,
            QStringList{"--maze", coopdyna::testing::paperTwoRobotsMaze(), "--exit-with-parent"} +
                extra);
    }
    ~RobotSim() {
        process_.terminate();
        if (!process_.waitForFinished(3000)) process_.kill();
        process_.waitForFinished(3000);
    }
    std::optional<QString> nextLine(int ms) {
        if (!QTest::qWaitFor(
                [&] { return process_.canReadLine() || process_.waitForReadyRead(10); }, ms))
            return std::nullopt;
        return QString::fromUtf8(process_.readLine()).trimmed();
    }
    std::optional<PoseLine> latestPose(int robot, int ms) {
        std::optional<PoseLine> last;
        static_cast<void>(QTest::qWaitFor(
            [&] { return process_.waitForReadyRead(10) || process_.canReadLine(); }, ms));
        while (process_.canReadLine()) {
            const QStringList f =
                QString::fromUtf8(process_.readLine()).split(' ', Qt::SkipEmptyParts);
            if (f.size() == 6 && f[0] == "pose" && f[2].toInt() == robot)
                last = PoseLine{f[1].toDouble(), robot, f[3].toDouble(), f[4].toDouble(),
                                f[5].toDouble()};
        }
        return last;
    }
    QProcess& process() { return process_; }

private:
    QProcess process_;
};

// Whether `p` has exited, waiting up to 20 ms for it. Not `return p.waitForFinished(50)` in a
// qWaitFor loop: waitForFinished() returns false when the QProcess already knows that the process
// has finished ("if this QProcess is already finished", Qt docs), and qWaitFor's event processing
// between two calls may be what notices the exit; the wait then ran to its timeout although the
// process had long gone (issue 5: the 70 s "hang", 3 runs in 8 under load, while `ps` showed
// coopdyna-cli gone after 7 s).
bool exited(QProcess& p) {
    if (p.state() != QProcess::NotRunning) p.waitForFinished(20);
    return p.state() == QProcess::NotRunning;
}

// The number of complete lines in `path` (0 if it does not exist yet).
int lineCount(const QString& path) {
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) return 0;
    return static_cast<int>(f.readAll().count('\n'));
}

// Writes a 1x4 corridor maze into `dir` and starts coopdyna-robotsim on it with its camera and
// calibration; false if it did not print its serial and camera lines within 5 s.
bool startRobotsimWithCamera(const QTemporaryDir& dir, QProcess& sim, QString& maze,
                             QString& calibration, QString& serial, QString& camera,
                             const QStringList& extra = {}) {
    maze = dir.filePath("corridor.maze");
    {
        QFile f(maze);
        if (!f.open(QIODevice::WriteOnly | QIODevice::Text)) return false;
        f.write("; name: corridor\n; cell: 0.25\nS..G\n");
    }
    calibration = dir.filePath("calibration.json");
    sim.start(COOPDYNA_ROBOTSIM,
              QStringList{"--maze", maze, "--robots", "1", "--time-scale", "5", "--http-port", "0",
                          "--write-calibration", calibration, "--exit-with-parent"} +
                  extra);
    return QTest::qWaitFor(
        [&] {
            while (sim.canReadLine()) {
                const QString line = QString::fromUtf8(sim.readLine()).trimmed();
                if (line.startsWith("serial: ")) serial = line.mid(8);
                if (line.startsWith("camera: ")) camera = line.mid(8);
            }
            if (serial.isEmpty() || camera.isEmpty()) sim.waitForReadyRead(20);
            return !serial.isEmpty() && !camera.isEmpty();
        },
        5000);
}

} // namespace

TEST(RobotSimProcess, TheRobotDrivesOnCommandsThroughThePtyAndStopsWhenTheLinkCloses) {
    RobotSim sim({"--robots", "1", "--time-scale", "4", "--print-poses", "0.05", "--no-camera"});
    const auto first = sim.nextLine(5000);
    ASSERT_TRUE(first) << sim.process().readAllStandardError().toStdString();
    ASSERT_TRUE(first->startsWith("serial: ")) << first->toStdString();
    const QString port = first->mid(8);

    const auto start = sim.latestPose(1, 2000);
    ASSERT_TRUE(start);
    {
        radio::RadioLinkSettings settings;
        settings.portName = port;
        settings.robots = 1;
        radio::RadioLink link(settings);
        QSignalSpy connected(&link, &radio::RadioLink::connected);
        link.connectToPort();
        ASSERT_TRUE(connected.wait(3000));
        link.setCommands({{true, 0.0}}); // straight on at cruise speed
        std::optional<PoseLine> now;
        ASSERT_TRUE(QTest::qWaitFor(
            [&] {
                if (auto p = sim.latestPose(1, 50)) now = p;
                return now && std::hypot(now->x - start->x, now->y - start->y) > 0.03;
            },
            8000));
    } // the link's destructor sends stop frames
    // Let the motors spin down, then the robot must hold still.
    QTest::qWait(300);
    const auto a = sim.latestPose(1, 500);
    QTest::qWait(400);
    const auto b = sim.latestPose(1, 500);
    ASSERT_TRUE(a && b);
    EXPECT_GT(b->time, a->time);
    EXPECT_NEAR(a->x, b->x, 1e-3);
    EXPECT_NEAR(a->y, b->y, 1e-3);
}

TEST(RobotSimProcess, BadArgumentsAreNamed) {
    QProcess p;
    p.start(COOPDYNA_ROBOTSIM,
            {"--maze", coopdyna::testing::paperTwoRobotsMaze(), "--robots", "0"});
    ASSERT_TRUE(p.waitForFinished(5000));
    EXPECT_EQ(p.exitCode(), 2);
    EXPECT_TRUE(p.readAllStandardError().contains("--robots"));
}

// --help tells what it does without options (WithoutAMazeItOpensThePapersTwoRobotArena checks it
// does): the paper's two-robot arena, 2 robots.
TEST(RobotSimProcess, HelpSaysItOpensThePapersArenaWithoutAMaze) {
    QProcess p;
    p.start(COOPDYNA_ROBOTSIM, {"--help"});
    ASSERT_TRUE(p.waitForFinished(5000));
    EXPECT_EQ(p.exitCode(), 0);
    const QString help = QString::fromUtf8(p.readAllStandardOutput()).simplified();
    EXPECT_TRUE(
        help.contains("--maze <FILE> The .maze file (default: the paper's two-robot arena)"))
        << help.toStdString();
    EXPECT_TRUE(help.contains("Number of robots (default 2 without --maze, else 1)"))
        << help.toStdString();
    EXPECT_FALSE(help.contains("required")) << help.toStdString();
}

// Without --maze it opens the paper's two-robot arena (built in) with 2 robots: both print poses
// at the paper maze's homes, and the calibration it writes frames that maze (its cell side).
TEST(RobotSimProcess, WithoutAMazeItOpensThePapersTwoRobotArena) {
    QTemporaryDir dir;
    const QString calibration = dir.filePath("cal.json");
    QProcess p;
    p.start(COOPDYNA_ROBOTSIM, {"--print-poses", "0.1", "--http-port", "0", "--write-calibration",
                                calibration, "--exit-with-parent"});
    std::set<int> robots;
    bool serial = false, camera = false;
    ASSERT_TRUE(QTest::qWaitFor(
        [&] {
            while (p.canReadLine()) {
                const QString line = QString::fromUtf8(p.readLine()).trimmed();
                serial |= line.startsWith("serial: /dev/");
                camera |= line.startsWith("camera: http://127.0.0.1:");
                const QStringList f = line.split(' ', Qt::SkipEmptyParts);
                if (f.size() == 6 && f[0] == "pose") robots.insert(f[2].toInt());
            }
            if (p.state() == QProcess::NotRunning) return true;
            p.waitForReadyRead(20);
            return serial && camera && robots.size() >= 2;
        },
        8000))
        << p.readAllStandardError().toStdString();
    EXPECT_TRUE(serial && camera);
    EXPECT_EQ(robots, (std::set<int>{1, 2}));
    EXPECT_TRUE(QFile::exists(calibration));
    p.terminate();
    p.waitForFinished(3000);
    // --robots still counts without --maze.
    QProcess q;
    q.start(COOPDYNA_ROBOTSIM, {"--robots", "1", "--no-camera", "--exit-with-parent"});
    ASSERT_TRUE(q.waitForStarted(3000));
    std::optional<QString> first;
    ASSERT_TRUE(QTest::qWaitFor(
        [&] {
            if (q.canReadLine())
                first = QString::fromUtf8(q.readLine()).trimmed();
            else
                q.waitForReadyRead(20);
            return first.has_value() || q.state() == QProcess::NotRunning;
        },
        5000));
    ASSERT_TRUE(first && first->startsWith("serial: ")) << q.readAllStandardError().toStdString();
    q.terminate();
    q.waitForFinished(3000);
}

// The app's real serial and capture code against coopdyna-robotsim: pty + MJPEG, no hardware.
TEST(RobotSimProcess, OneRobotCompletesATrialThroughRobotsimWithTheHardwareRig) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    QProcess sim;
    QString maze, calibration, serial, camera;
    ASSERT_TRUE(startRobotsimWithCamera(dir, sim, maze, calibration, serial, camera))
        << sim.readAllStandardError().toStdString();

    const QString csv = dir.filePath("legs.csv");
    QProcess cli;
    cli.start(COOPDYNA_CLI,
              {"run",  "--rig",    "hardware",  "--maze",        maze,        "--robots",
               "1",    "--mode",   "symmetric", "--trials",      "1",         "--planning-steps",
               "30",   "--camera", camera,      "--calibration", calibration, "--serial",
               serial, "--csv",    csv,         "--max-seconds", "60"});
    // The CSV gets its last row (the back leg) when the trial ends; from then on the exit must be
    // bounded: stop frames, the capture thread (its longest blocking call is an FFmpeg read,
    // 3 s timeout), the radio and engine threads.
    QElapsedTimer sinceLastRow;
    const bool done = QTest::qWaitFor(
        [&] {
            if (!sinceLastRow.isValid() && lineCount(csv) >= 3) sinceLastRow.start();
            return exited(cli);
        },
        70000);
    const qint64 exitMs = sinceLastRow.isValid() ? sinceLastRow.elapsed() : -1;
    sim.terminate();
    sim.waitForFinished(3000);
    if (!done) cli.kill();
    ASSERT_TRUE(done) << cli.readAllStandardError().toStdString()
                      << "\nrobotsim: " << sim.readAllStandardError().toStdString();
    ASSERT_EQ(cli.exitCode(), 0) << cli.readAllStandardError().toStdString();
    std::cout << "[ measure  ] coopdyna-cli exited " << exitMs << " ms after the last CSV row\n";
    EXPECT_GE(exitMs, 0);
    EXPECT_LT(exitMs, 5000) << "shutdown after the trial is bounded";
    QFile file(csv);
    ASSERT_TRUE(file.open(QIODevice::ReadOnly | QIODevice::Text));
    const QStringList lines = QString::fromUtf8(file.readAll()).split('\n', Qt::SkipEmptyParts);
    ASSERT_EQ(lines.size(), 3);
    EXPECT_TRUE(lines[1].startsWith("1,1,1,forward,"));
    EXPECT_TRUE(lines[2].startsWith("1,1,1,back,"));
    EXPECT_GE(lines[1].split(',')[4].toInt(), 3);
    EXPECT_GE(lines[2].split(',')[4].toInt(), 3);
    // The simulated robot never touched a wall on the way.
    EXPECT_FALSE(sim.readAllStandardError().contains("touched"));
}

// Shutdown is bounded whatever the devices do: coopdyna-robotsim is frozen (SIGSTOP) mid-trial, so
// the MJPEG connection stays open with no frame on it and nobody reads the pty. The CLI pauses
// the trial, gives up at --max-seconds and must then exit within the longest blocking call of
// a device thread: the capture's FFmpeg read (3 s timeout) or reopen (5 s open timeout).
//
// --max-seconds counts from the trial's start, the camera's opening included, and the pause comes
// 0.5 s after the freeze: 6 s leaves the start-up 5.5 s, more than FFmpeg's own 5 s open timeout,
// and the start-up's time is asserted below that room, so a slow start names itself.
TEST(RobotSimProcess, TheCliExitsInBoundedTimeWhenRobotsimFreezesMidTrial) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    QProcess sim;
    QString maze, calibration, serial, camera;
    ASSERT_TRUE(startRobotsimWithCamera(dir, sim, maze, calibration, serial, camera,
                                        {"--print-poses", "0.05"}))
        << sim.readAllStandardError().toStdString();
    constexpr int maxSeconds = 6;
    constexpr int staleMs = 500; // the run's --stale-after for the hardware rig (0.5 s)
    QProcess cli;
    QElapsedTimer sinceStart;
    sinceStart.start();
    cli.start(COOPDYNA_CLI,
              {"run", "--rig", "hardware", "--maze", maze, "--robots", "1", "--mode", "symmetric",
               "--trials", "1", "--camera", camera, "--calibration", calibration, "--serial",
               serial, "--max-seconds", QString::number(maxSeconds)});
    QByteArray err;
    // Running: the robot has left its home, so the camera tracks it and the trial drives it. Not
    // "the start-up pause ended": there is no such pause when the first poses are tracked before
    // the first control cycle, and waiting for it let the trial finish unfrozen (session 10).
    std::optional<std::pair<double, double>> home;
    bool moved = false;
    const bool running = QTest::qWaitFor(
        [&] {
            cli.waitForReadyRead(5);
            err += cli.readAllStandardError();
            sim.waitForReadyRead(5);
            while (sim.canReadLine()) {
                const QStringList f =
                    QString::fromUtf8(sim.readLine()).split(' ', Qt::SkipEmptyParts);
                if (f.size() != 6 || f[0] != "pose" || f[2].toInt() != 1) continue;
                const std::pair<double, double> at{f[3].toDouble(), f[4].toDouble()};
                if (!home) home = at;
                moved |= std::hypot(at.first - home->first, at.second - home->second) > 0.02;
            }
            return moved || cli.state() == QProcess::NotRunning;
        },
        10000);
    const qint64 runningMs = sinceStart.elapsed();
    const auto simPid = static_cast<pid_t>(sim.processId());
    ASSERT_GT(simPid, 0); // kill(0, ...) would signal the whole process group
    ASSERT_EQ(::kill(simPid, SIGSTOP), 0);
    const bool done = QTest::qWaitFor([&] { return exited(cli); }, 30000);
    const qint64 exitMs = sinceStart.elapsed();
    ::kill(simPid, SIGCONT);
    sim.terminate();
    sim.waitForFinished(3000);
    if (!done) cli.kill();
    err += cli.readAllStandardError();
    ASSERT_TRUE(running && moved) << "the robot is driven before the freeze\n" << err.toStdString();
    ASSERT_TRUE(done) << err.toStdString();
    std::cout << "[ measure  ] robotsim frozen: running " << runningMs
              << " ms after the CLI's start, coopdyna-cli exited " << exitMs
              << " ms after its start (--max-seconds " << maxSeconds << ")\n";
    ASSERT_LT(runningMs + staleMs, maxSeconds * 1000)
        << "the start-up left no room for the pause before --max-seconds\n"
        << err.toStdString();
    EXPECT_EQ(cli.exitCode(), 1) << err.toStdString();
    EXPECT_TRUE(err.contains("did not finish within --max-seconds")) << err.toStdString();
    // The pause is logged with its typed cause (the keys of events.log) and the camera's words.
    const std::vector<SessionEvent> events = rigEvents(err);
    EXPECT_TRUE(std::any_of(events.begin(), events.end(), [](const SessionEvent& e) {
        return e.type == SessionEventType::Paused && e.cause == RunCause::TrackingLost &&
               e.text ==
                   QLatin1String("tracking lost: robot 1 (camera: no frame for more than 0.5 s)");
    })) << err.toStdString();
    // A start-up pause (no pose yet at the first control cycle) may or may not have come; if it
    // did, its end carries its typed cause.
    EXPECT_TRUE(std::all_of(events.begin(), events.end(), [](const SessionEvent& e) {
        return e.type != SessionEventType::Resumed || e.cause == RunCause::TrackingLost;
    })) << err.toStdString();
    EXPECT_GE(exitMs, maxSeconds * 1000);
    EXPECT_LT(exitMs, maxSeconds * 1000 + 6000) << err.toStdString();
}

namespace {

// Whether process `pid` still runs (a zombie, ended but not reaped, does not count).
bool processRuns(qint64 pid) {
    QFile stat(QStringLiteral("/proc/%1/stat").arg(pid));
    if (!stat.open(QIODevice::ReadOnly)) return false;
    const QByteArray text = stat.readAll();
    const qsizetype close = text.lastIndexOf(')'); // the state follows the command name
    return close >= 0 && close + 2 < text.size() && text[close + 2] != 'Z';
}

} // namespace

TEST(RobotSimProcess, WithExitWithParentItEndsWhenItsParentIsKilled) {
    // A parent that starts robotsim and prints its pid, then is SIGKILLed (as ctest kills a test
    // that hangs): robotsim must not stay behind holding its pty and port.
    QProcess parent;
    parent.start(
        QStringLiteral("/bin/sh"),
        {"-c",
         QStringLiteral("\"$0\" --maze \"$1\" --no-camera --exit-with-parent & echo $!; wait"),
         QStringLiteral(COOPDYNA_ROBOTSIM), coopdyna::testing::paperTwoRobotsMaze()});
    ASSERT_TRUE(parent.waitForReadyRead(10000));
    bool ok = false;
    const qint64 sim = parent.readLine().trimmed().toLongLong(&ok);
    ASSERT_TRUE(ok && sim > 0);
    QTest::qWait(500); // robotsim is up (it has set its parent-death signal first thing)
    ASSERT_TRUE(processRuns(sim));
    parent.kill();
    ASSERT_TRUE(parent.waitForFinished(5000));
    EXPECT_TRUE(QTest::qWaitFor([&] { return !processRuns(sim); }, 5000))
        << "robotsim " << sim << " outlived its parent";
    if (processRuns(sim)) ::kill(static_cast<pid_t>(sim), SIGKILL);
}
