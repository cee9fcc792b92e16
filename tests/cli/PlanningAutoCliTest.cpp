// `--planning auto` as a user meets it: the rig takes it, the grid executor refuses it.
#include "support/CliProcess.h"

#include <QRegularExpression>
#include <gtest/gtest.h>

using coopdyna::testing::CliResult;
using coopdyna::testing::mazePath;
using coopdyna::testing::runCli;

TEST(PlanningAutoCli, TheGridExecutorRefusesItWithExitTwoAndSaysWhy) {
    const CliResult r = runCli({"experiment", "--maze", mazePath("figure1-4x4.maze"), "--mode",
                                "symmetric", "--planning", "auto"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("--planning auto: only on the rig")) << r.err.toStdString();
    EXPECT_TRUE(r.out.isEmpty());
}

TEST(PlanningAutoCli, BadPlanningOptionsExitTwoNamingTheOption) {
    const QString maze = mazePath("figure1-4x4.maze");
    CliResult r = runCli({"run", "--maze", maze, "--mode", "symmetric", "--planning", "sometimes",
                          "--time-scale", "0", "--poses", "truth"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("--planning: 'sometimes' is not fixed or auto"))
        << r.err.toStdString();
    r = runCli({"run", "--maze", maze, "--mode", "symmetric", "--planning-cap", "500",
                "--time-scale", "0", "--poses", "truth"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("--planning-cap: only with --planning auto")) << r.err.toStdString();
    // The cap may not undercut the minimum K.
    r = runCli({"run", "--maze", maze, "--mode", "symmetric", "--planning", "auto",
                "--planning-cap", "50", "--planning-steps", "100", "--time-scale", "0", "--poses",
                "truth"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("planning cap must be at least the planning steps K"))
        << r.err.toStdString();
}

// On the simulated rig the run finishes, says it planned automatically and reports each robot's
// planning: every real step had at least K = 20 steps, all of them right after its learning.
TEST(PlanningAutoCli, TheSimulatedRigRunsItAndReportsTheDecisionsTimingAndPlanning) {
    const CliResult r = runCli({"run",
                                "--maze",
                                mazePath("figure1-4x4.maze"),
                                "--robots",
                                "2",
                                "--trials",
                                "1",
                                "--planning",
                                "auto",
                                "--planning-steps",
                                "20",
                                "--planning-cap",
                                "5000",
                                "--time-scale",
                                "0",
                                "--poses",
                                "truth",
                                "--seed",
                                "4",
                                "--planner",
                                "dyna-pi"});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    // Dyna-PI's free-space rule (the prioritized planner always plans free space).
    EXPECT_TRUE(r.out.contains(" planning auto planning-cap 5000 free-space auto (on)\n"))
        << r.out.toStdString();
    EXPECT_TRUE(r.out.contains("decision due->issued: median ")) << r.out.toStdString();
    for (const char* robot : {"robot 1 planning: ", "robot 2 planning: "}) {
        const QRegularExpression line(
            QString(robot) + R"(\d+ steps/s, per real step min (\d+) median \d+ max (\d+), )"
                             R"(of which after the learning median (\d+) max (\d+))");
        const auto m = line.match(r.out);
        ASSERT_TRUE(m.hasMatch()) << robot << r.out.toStdString();
        EXPECT_GE(m.captured(1).toLong(), 20) << robot;
        EXPECT_LE(m.captured(2).toLong(), 5000) << robot;
        EXPECT_GE(m.captured(3).toLong(), 20) << robot;
        EXPECT_LE(m.captured(4).toLong(), m.captured(2).toLong()) << robot;
    }
    // The shadows: how long the copies took, and what became of each planning interval (swapped
    // in, or discarded because the thread had not parked within the bound).
    EXPECT_TRUE(r.out.contains("planning shadow copy: median ")) << r.out.toStdString();
    const QRegularExpression intervals(
        R"(planning intervals: (\d+), swapped in (\d+), discarded (\d+) \((\d+) steps; the )"
        R"(thread not parked within 0\.200 ms\))");
    const auto m = intervals.match(r.out);
    ASSERT_TRUE(m.hasMatch()) << r.out.toStdString();
    EXPECT_GT(m.captured(1).toLong(), 0);
    EXPECT_LE(m.captured(2).toLong() + m.captured(3).toLong(), m.captured(1).toLong());
}
