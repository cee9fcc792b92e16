// Scripted changes of the world from the command line (issue 29): experiment --change,
// --step-budget and --reward-csv, the same in a sweep, and a killed run with changes resumed.
#include "support/CliProcess.h"
#include "support/FileBytes.h"

#include <QFile>
#include <QTemporaryDir>
#include <gtest/gtest.h>

namespace {

using Result = coopdyna::testing::CliResult;
using coopdyna::testing::fileBytes;
using coopdyna::testing::fileLines;
using coopdyna::testing::runCli;

QString maze(const char* name) {
    return coopdyna::testing::mazePath(name);
}

void write(const QString& path, const QByteArray& text) {
    QFile f(path);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write(text);
}

// The checkpoint without its options line (the second: the CSV's path differs).
QByteArray withoutOptionsLine(const QByteArray& checkpoint) {
    const qsizetype first = checkpoint.indexOf('\n');
    const qsizetype second = checkpoint.indexOf('\n', first + 1);
    if (first < 0 || second < 0) return checkpoint;
    return checkpoint.left(first + 1) + checkpoint.mid(second + 1);
}

} // namespace

TEST(WorldChangeCli, BadChangesAreClearErrorsNamingTheProblem) {
    QTemporaryDir dir;
    const QString bad = dir.filePath("bad.maze");
    write(bad, "........G\n....x....\n");
    const QStringList base{"experiment",    "--maze", maze("shortcut-maze.maze"), "--mode", "dyna",
                           "--step-budget", "100"};
    struct Case {
        QString change;
        QString expected;
    };
    const std::vector<Case> cases{
        {"3000", "--change: '3000' is not STEP:FILE.maze"},
        {"soon:" + maze("shortcut-maze-after.maze"), "'soon' in"},
        {"-5:" + maze("shortcut-maze-after.maze"), "is not a step"},
        {"10:" + dir.filePath("missing.maze"), "missing.maze"},
        {"10:" + bad, bad + ":2:5"},
        {"10:" + maze("figure1-4x4.maze"), "the new maze is 4 x 4, this run's is 6 x 9"},
    };
    for (const Case& c : cases) {
        const Result r = runCli(base + QStringList{"--change", c.change});
        EXPECT_EQ(r.exitCode, 2) << c.change.toStdString();
        EXPECT_TRUE(r.err.contains(c.expected))
            << c.change.toStdString() << ": " << r.err.toStdString();
    }
}

// The budget ends the run; the reward CSV counts the goal arrivals, one row each, at the team's
// real steps; the shortcut that opens is taken by Dyna-Q+ (the summary's cumulative rewards).
TEST(WorldChangeCli, TheStepBudgetEndsTheRunAndTheRewardCsvCountsEveryArrival) {
    QTemporaryDir dir;
    const Result r =
        runCli({"experiment", "--maze", maze("shortcut-maze.maze"), "--mode", "dyna", "--planner",
                "dyna-q-plus", "--alpha", "1", "--planning-steps", "50", "--step-budget", "1500",
                "--change", "600:" + maze("shortcut-maze-after.maze"), "--csv",
                dir.filePath("legs.csv"), "--reward-csv", dir.filePath("reward.csv")});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QStringList legs = fileLines(dir.filePath("legs.csv"));
    const QStringList reward = fileLines(dir.filePath("reward.csv"));
    ASSERT_GT(legs.size(), 20);
    EXPECT_EQ(reward[0], "run,step,robot,trial,team_reward");
    ASSERT_EQ(reward.size(), legs.size()); // every leg of classic Dyna ends at the goal
    long steps = 0, previous = 0;
    for (int i = 1; i < legs.size(); ++i) {
        steps += legs[i].section(',', 4, 4).toLong();
        const long at = reward[i].section(',', 1, 1).toLong();
        EXPECT_EQ(at, steps) << "row " << i; // one robot: its steps are the team's
        EXPECT_GT(at, previous);
        EXPECT_EQ(reward[i].section(',', 4, 4).toLong(), i);
        previous = at;
    }
    EXPECT_LE(steps, 1500);
    EXPECT_TRUE(r.out.contains("change 1 (")) << r.out.toStdString();
    EXPECT_TRUE(r.out.contains("applied in 1 of 1 run")) << r.out.toStdString();
    EXPECT_TRUE(r.out.contains("cumulative reward (mean over 1 runs) at step 500: "))
        << r.out.toStdString();
}

// A team run with two changes killed before, between and after them and resumed each time ends
// with the uninterrupted run's legs, byte for byte, and its final checkpoint.
TEST(WorldChangeCli, AKilledRunWithChangesResumesByteIdentical) {
    QTemporaryDir ref, killed;
    auto args = [&](const QTemporaryDir& d) {
        return QStringList{"experiment",
                           "--maze",
                           maze("shortcut-maze.maze"),
                           "--robots",
                           "2",
                           "--planner",
                           "dyna-q-plus",
                           "--step-budget",
                           "2400",
                           "--change",
                           "600:" + maze("shortcut-maze-after.maze"),
                           "--change",
                           "1200:" + maze("shortcut-maze.maze"),
                           "--loss",
                           "0.2",
                           "--csv",
                           d.filePath("legs.csv")};
    };
    const Result whole = runCli(args(ref) + QStringList{"--checkpoint", ref.filePath("run.ckpt")});
    ASSERT_EQ(whole.exitCode, 0) << whole.err.toStdString();
    ASSERT_TRUE(fileBytes(ref.filePath("run.ckpt")).contains("\nworld steps "));
    const QStringList kills{"1:100", "1:450", "1:900"}; // before, between, after the changes
    for (int k = 0; k < kills.size(); ++k) {
        QStringList a = args(killed);
        a << (k == 0 ? "--checkpoint" : "--resume") << killed.filePath("run.ckpt");
        a << "--kill-at-tick" << kills[k];
        const Result r = runCli(a);
        EXPECT_EQ(r.exitCode, -1) << "kill at " << kills[k].toStdString() << ": "
                                  << r.err.toStdString();
    }
    const Result resumed =
        runCli(args(killed) + QStringList{"--resume", killed.filePath("run.ckpt")});
    ASSERT_EQ(resumed.exitCode, 0) << resumed.err.toStdString();
    EXPECT_EQ(fileBytes(killed.filePath("legs.csv")), fileBytes(ref.filePath("legs.csv")));
    EXPECT_EQ(withoutOptionsLine(fileBytes(killed.filePath("run.ckpt"))),
              withoutOptionsLine(fileBytes(ref.filePath("run.ckpt"))));
}

TEST(WorldChangeCli, ASweepRunsChangesAndRefusesOnesThatCanNeverApply) {
    QTemporaryDir dir;
    const QString config = dir.filePath("sweep.json");
    write(config, QByteArray("{\"mazes\": [\"") + maze("shortcut-maze.maze").toUtf8() +
                      "\"], \"modes\": \"dyna\", \"robots\": 1, \"planners\": \"dyna-q-plus\", "
                      "\"alpha\": 1, \"step-budget\": 800, \"runs\": 2, \"variants\": ["
                      "{\"label\": \"static\"}, {\"label\": \"opens\", \"changes\": [\"300:" +
                      maze("shortcut-maze-after.maze").toUtf8() + "\"]}]}");
    const Result r = runCli({"sweep", "--config", config, "--out", dir.filePath("out.csv")});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QStringList rows = fileLines(dir.filePath("out.csv"));
    long staticSteps = 0, opensSteps = 0;
    for (int i = 1; i < rows.size(); ++i) {
        const QStringList cells = rows[i].split(',');
        (rows[i].contains(",static,") ? staticSteps : opensSteps) += cells[31].toLong();
    }
    EXPECT_GT(staticSteps, 0);
    EXPECT_LE(staticSteps, 2 * 800); // the budget ends each run
    EXPECT_LE(opensSteps, 2 * 800);

    write(config, QByteArray("{\"mazes\": [\"") + maze("shortcut-maze.maze").toUtf8() +
                      "\"], \"changes\": [\"10:" + maze("figure1-4x4.maze").toUtf8() + "\"]}");
    const Result bad = runCli({"sweep", "--config", config, "--out", dir.filePath("bad.csv")});
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_TRUE(bad.err.contains("changes: change 1 (step 10")) << bad.err.toStdString();
    EXPECT_TRUE(bad.err.contains("4 x 4")) << bad.err.toStdString();
    EXPECT_FALSE(QFile::exists(dir.filePath("bad.csv")));
}
