#include "radio/RadioLink.h"

#include <QProcess>
#include <QSignalSpy>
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
        if (!QTest::qWaitFor([&] { return process_.canReadLine() || process_.waitForReadyRead(10); }, ms))
            return std::nullopt;
        return QString::fromUtf8(process_.readLine()).trimmed();
    }
    std::optional<PoseLine> latestPose(int robot, int ms) {
        std::optional<PoseLine> last;
        static_cast<void>(QTest::qWaitFor([&] { return process_.waitForReadyRead(10) || process_.canReadLine(); }, ms));
        while (process_.canReadLine()) {
            const QStringList f = QString::fromUtf8(process_.readLine()).split(' ', Qt::SkipEmptyParts);
            if (f.size() == 6 && f[0] == "pose" && f[2].toInt() == robot)
                last = PoseLine{f[1].toDouble(), robot, f[3].toDouble(), f[4].toDouble(), f[5].toDouble()};
        }
        return last;
    }
    QProcess& process() { return process_; }

private:
    QProcess process_;
};

} // namespace

TEST(RobotSimProcess, TheRobotDrivesOnCommandsThroughThePtyAndStopsWhenTheLinkCloses) {
    RobotSim sim({"--robots", "1", "--time-scale", "4", "--print-poses", "0.05"});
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
        ASSERT_TRUE(QTest::qWaitFor([&] {
            if (auto p = sim.latestPose(1, 50)) now = p;
            return now && std::hypot(now->x - start->x, now->y - start->y) > 0.03;
        }, 8000));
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
