#include "radio/RadioLink.h"

#include <QFile>
#include <QProcess>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <gtest/gtest.h>
#include <optional>

using namespace coopdyna;

namespace {

const QString kMaze = QString(COOPDYNA_MAZE_DIR) + "/paper-two-robots.maze";

struct PoseLine {
    double time = 0;
    int robot = 0;
    double x = 0, y = 0, heading = 0;
};

// The simulator process and its stdout, line by line.
class RobotSim {
public:
    explicit RobotSim(const QStringList& extra) {
        process_.start(COOPDYNA_ROBOTSIM, QStringList{"--maze", kMaze} + extra);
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
    p.start(COOPDYNA_ROBOTSIM, {"--maze", kMaze, "--robots", "0"});
    ASSERT_TRUE(p.waitForFinished(5000));
    EXPECT_EQ(p.exitCode(), 2);
    EXPECT_TRUE(p.readAllStandardError().contains("--robots"));
}

// The app's real serial and capture code against coopdyna-robotsim: pty + MJPEG, no hardware.
// DISABLED: run from a shell the same two commands finish the trial every time (docs/rig.md), but
// under this QProcess harness coopdyna-cli often does not exit after the trial (under
// investigation); run it with --gtest_also_run_disabled_tests.
TEST(RobotSimProcess, OneRobotCompletesATrialThroughRobotsimWithTheHardwareRig) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString maze = dir.filePath("corridor.maze");
    {
        QFile f(maze);
        ASSERT_TRUE(f.open(QIODevice::WriteOnly | QIODevice::Text));
        f.write("; name: corridor\n; cell: 0.25\nS..G\n");
    }
    const QString calibration = dir.filePath("calibration.json");
    QProcess sim;
    sim.start(COOPDYNA_ROBOTSIM, {"--maze", maze, "--robots", "1", "--time-scale", "5",
                                  "--http-port", "0", "--write-calibration", calibration});
    ASSERT_TRUE(sim.waitForReadyRead(5000));
    QString serial, camera;
    ASSERT_TRUE(QTest::qWaitFor(
        [&] {
            while (sim.canReadLine()) {
                const QString line = QString::fromUtf8(sim.readLine()).trimmed();
                if (line.startsWith("serial: ")) serial = line.mid(8);
                if (line.startsWith("camera: ")) camera = line.mid(8);
            }
            if (serial.isEmpty() || camera.isEmpty()) sim.waitForReadyRead(20);
            return !serial.isEmpty() && !camera.isEmpty();
        },
        5000));

    const QString csv = dir.filePath("legs.csv");
    QProcess cli;
    cli.start(COOPDYNA_CLI,
              {"run",  "--rig",    "hardware",  "--maze",        maze,        "--robots",
               "1",    "--mode",   "symmetric", "--trials",      "1",         "--planning-steps",
               "30",   "--camera", camera,      "--calibration", calibration, "--serial",
               serial, "--csv",    csv,         "--max-seconds", "60"});
    const bool done = QTest::qWaitFor([&] { return cli.waitForFinished(50); }, 70000);
    sim.terminate();
    sim.waitForFinished(3000);
    if (!done) cli.kill();
    ASSERT_TRUE(done) << cli.readAllStandardError().toStdString()
                      << "\nrobotsim: " << sim.readAllStandardError().toStdString();
    ASSERT_EQ(cli.exitCode(), 0) << cli.readAllStandardError().toStdString();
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
