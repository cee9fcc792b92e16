#include "support/CliProcess.h"
#include "support/FileBytes.h"

#include <QFile>
#include <QTemporaryDir>
#include <gtest/gtest.h>

namespace {

using coopdyna::testing::CliResult;
using coopdyna::testing::runCli;

} // namespace

// `experiment --jobs N` runs the independent runs on N threads; every output is the bytes of
// --jobs 1: the CSV, the trace, the summary on stdout and the capped-leg notes on stderr.
TEST(ExperimentJobs, SameBytesAsOneThread) {
    QTemporaryDir dir;
    const QStringList base{
        "experiment", "--maze",    coopdyna::testing::mazePath("dyna-maze.maze"),
        "--robots",   "3",         "--runs",
        "7",          "--trials",  "3",
        "--seed",     "5",         "--max-steps",
        "100",        "--planner", "dyna-pi"}; // some of Dyna-PI's legs reach the cap
    CliResult one, many[2];
    one = runCli(base + QStringList{"--jobs", "1", "--csv", dir.filePath("1.csv"), "--trace",
                                    dir.filePath("1.trace")});
    ASSERT_EQ(one.exitCode, 0) << one.err.toStdString();
    // Some legs reach --max-steps (a note each on stderr), some do not: both orders are tested.
    ASSERT_TRUE(one.err.contains("reached --max-steps 100")) << one.err.toStdString();
    const QByteArray csv = coopdyna::testing::fileBytes(dir.filePath("1.csv"));
    ASSERT_GT(csv.count('\n'), 1 + 7 * 3);
    const QStringList jobs{"2", "4"};
    for (int i = 0; i < 2; ++i) {
        const QString tag = "j" + jobs[i];
        many[i] = runCli(base + QStringList{"--jobs", jobs[i], "--csv", dir.filePath(tag + ".csv"),
                                            "--trace", dir.filePath(tag + ".trace")});
        ASSERT_EQ(many[i].exitCode, 0) << many[i].err.toStdString();
        EXPECT_EQ(coopdyna::testing::fileBytes(dir.filePath(tag + ".csv")), csv)
            << "--jobs " << jobs[i].toStdString();
        EXPECT_EQ(coopdyna::testing::fileBytes(dir.filePath(tag + ".trace")),
                  coopdyna::testing::fileBytes(dir.filePath("1.trace")));
        EXPECT_EQ(many[i].out, one.out);
        EXPECT_EQ(many[i].err, one.err);
    }
    // Another seed gives other bytes: the comparison can fail.
    const CliResult other = runCli(base + QStringList{"--seed", "6", "--jobs", "2"});
    EXPECT_NE(other.out, one.out);
}

TEST(ExperimentJobs, CheckpointsAndBadCountsAreRefused) {
    QTemporaryDir dir;
    const QString maze = coopdyna::testing::mazePath("dyna-maze.maze");
    CliResult r = runCli({"experiment", "--maze", maze, "--runs", "2", "--jobs", "2",
                          "--checkpoint", dir.filePath("c.ckpt"), "--csv", dir.filePath("c.csv")});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("leave out --jobs")) << r.err.toStdString();
    EXPECT_FALSE(QFile::exists(dir.filePath("c.csv")));
    EXPECT_FALSE(QFile::exists(dir.filePath("c.ckpt")));
    r = runCli({"experiment", "--maze", maze, "--jobs", "0"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("--jobs")) << r.err.toStdString();
    // --jobs is not one of the options a checkpoint must match: --jobs 1 resumes without it.
    r = runCli({"experiment", "--maze", maze, "--runs", "2", "--trials", "2", "--jobs", "1",
                "--checkpoint", dir.filePath("d.ckpt"), "--csv", dir.filePath("d.csv")});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    r = runCli({"experiment", "--maze", maze, "--runs", "2", "--trials", "2", "--resume",
                dir.filePath("d.ckpt"), "--csv", dir.filePath("d.csv")});
    EXPECT_EQ(r.exitCode, 0) << r.err.toStdString();
    // Without the CSV a resumed summary would miss the legs before the checkpoint: refused.
    r = runCli({"experiment", "--maze", maze, "--checkpoint", dir.filePath("e.ckpt")});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("need --csv FILE")) << r.err.toStdString();
    EXPECT_FALSE(QFile::exists(dir.filePath("e.ckpt")));
}
