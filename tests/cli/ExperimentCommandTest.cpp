#include "support/CliProcess.h"

#include <QDir>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <gtest/gtest.h>

namespace {

using Result = coopdyna::testing::CliResult;
using coopdyna::testing::fileLines;
using coopdyna::testing::runCli;

QString maze(const char* name) {
    return coopdyna::testing::mazePath(name);
}
QStringList lines(const QString& path) {
    return fileLines(path);
}

} // namespace

TEST(ExperimentCli, CsvHasOneRowPerLegWithTheExactHeader) {
    QTemporaryDir dir;
    const QString csv = dir.filePath("legs.csv");
    const Result r = runCli({"experiment", "--maze", maze("dyna-maze.maze"), "--mode", "symmetric",
                             "--trials", "3", "--runs", "2", "--csv", csv});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QStringList rows = lines(csv);
    ASSERT_EQ(rows.size(), 1 + 2 * 3 * 2);
    EXPECT_EQ(rows[0], "run,robot,trial,leg,steps,deadlocks");
    EXPECT_EQ(rows[1].section(',', 0, 3), "1,1,1,forward");
    EXPECT_EQ(rows[2].section(',', 0, 3), "1,1,1,back");
    EXPECT_EQ(rows[12].section(',', 0, 3), "2,1,3,back");
    for (int i = 1; i < rows.size(); ++i)
        EXPECT_GE(rows[i].section(',', 4, 4).toInt(), 14);
    EXPECT_TRUE(r.out.contains("shortest path: robot 1 14"));
}

TEST(ExperimentCli, SameArgumentsSameOutputByteForByte) {
    QTemporaryDir dir;
    const QStringList base{"experiment", "--maze", maze("paper-two-robots.maze"), "--runs", "3",
                           "--trials",   "2"};
    const Result a = runCli(
        base + QStringList{"--csv", dir.filePath("a.csv"), "--trace", dir.filePath("a.trace")});
    const Result b = runCli(
        base + QStringList{"--csv", dir.filePath("b.csv"), "--trace", dir.filePath("b.trace")});
    ASSERT_EQ(a.exitCode, 0) << a.err.toStdString();
    EXPECT_EQ(a.out, b.out);
    EXPECT_EQ(lines(dir.filePath("a.csv")), lines(dir.filePath("b.csv")));
    EXPECT_EQ(lines(dir.filePath("a.trace")), lines(dir.filePath("b.trace")));
    const Result c = runCli(base + QStringList{"--seed", "2"});
    EXPECT_NE(a.out, c.out);
}

TEST(ExperimentCli, TraceHasOneRowPerRobotPerTick) {
    QTemporaryDir dir;
    const QString trace = dir.filePath("t.csv");
    const Result r = runCli({"experiment", "--maze", maze("figure1-4x4.maze"), "--mode",
                             "symmetric", "--trials", "1", "--trace", trace});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QStringList rows = lines(trace);
    ASSERT_GT(rows.size(), 6);
    EXPECT_EQ(rows[0], "run,tick,robot,row,col,action,next_row,next_col,kind");
    // Each row continues where the previous one ended, and moves at most one cell.
    for (int i = 2; i < rows.size(); ++i) {
        const QStringList prev = rows[i - 1].split(','), cur = rows[i].split(',');
        ASSERT_EQ(cur.size(), 9);
        EXPECT_EQ(cur[1].toInt(), prev[1].toInt() + 1);
        EXPECT_EQ(cur[3], prev[6]);
        EXPECT_EQ(cur[4], prev[7]);
        const int d =
            std::abs(cur[3].toInt() - cur[6].toInt()) + std::abs(cur[4].toInt() - cur[7].toInt());
        EXPECT_LE(d, 1);
        EXPECT_TRUE(QStringList({"left", "right", "up", "down", "wait"}).contains(cur[5]));
    }
    EXPECT_EQ(rows[1].section(',', 3, 4), "0,0"); // starts at home (0,0), as in Figure 1
}

TEST(ExperimentCli, BadInputExitsTwoAndNamesTheProblem) {
    QTemporaryDir dir;
    const QString bad = dir.filePath("bad.maze");
    {
        QFile f(bad);
        ASSERT_TRUE(f.open(QIODevice::WriteOnly));
        f.write("; a maze\nS..\n.?G\n");
    }
    Result r = runCli({"experiment", "--maze", bad});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains(bad + ":3:2: unexpected character '?'")) << r.err.toStdString();

    r = runCli({"experiment", "--maze", maze("dyna-maze.maze"), "--alpha", "fast"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("--alpha: 'fast' is not a number")) << r.err.toStdString();
    r = runCli({"experiment", "--maze", maze("dyna-maze.maze"), "--loss", "1.5"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("loss")) << r.err.toStdString();
    r = runCli({"experiment", "--maze", maze("dyna-maze.maze"), "--deadlock", "panic"});
    EXPECT_EQ(r.exitCode, 2);
    r = runCli({"experiment", "--maze", dir.filePath("missing.maze")});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("no such file"));
    r = runCli({"experiment"});
    EXPECT_EQ(r.exitCode, 2);
    r = runCli({"no-such-command"});
    EXPECT_EQ(r.exitCode, 2);
    // Nothing was written for a refused run.
    const QString csv = dir.filePath("never.csv");
    r = runCli({"experiment", "--maze", bad, "--csv", csv});
    EXPECT_FALSE(QFile::exists(csv));
}

TEST(ExperimentCli, MaxStepsIsReportedAndTheRunStillEnds) {
    QTemporaryDir dir;
    const QString csv = dir.filePath("capped.csv");
    const Result r = runCli({"experiment", "--maze", maze("dyna-maze.maze"), "--mode", "symmetric",
                             "--max-steps", "10", "--csv", csv});
    EXPECT_EQ(r.exitCode, 0);
    EXPECT_TRUE(r.err.contains("reached --max-steps 10")) << r.err.toStdString();
    const QStringList rows = lines(csv);
    ASSERT_EQ(rows.size(), 2);
    EXPECT_EQ(rows[1], "1,1,1,forward,10,0");
}
