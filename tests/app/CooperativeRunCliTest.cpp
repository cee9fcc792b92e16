// `coopdyna-cli experiment` in its default cooperative mode: the CSV and the trace of a team run.
#include "support/CliProcess.h"

#include <QFile>
#include <QMap>
#include <QProcess>
#include <QSet>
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

struct TraceRow {
    int run, tick, robot, row, col, nextRow, nextCol;
    QString action, kind;
};

TraceRow parse(const QString& line) {
    const QStringList f = line.split(',');
    EXPECT_EQ(f.size(), 9) << line.toStdString();
    if (f.size() != 9) return {};
    return {f[0].toInt(), f[1].toInt(), f[2].toInt(), f[3].toInt(), f[4].toInt(),
            f[6].toInt(), f[7].toInt(), f[5],         f[8]};
}

} // namespace

TEST(CooperativeCli, CsvHasEveryRobotsLegsInOrder) {
    QTemporaryDir dir;
    const QString csv = dir.filePath("legs.csv");
    // No --mode: cooperative with 2 robots is the default.
    const Result r = runCli({"experiment", "--maze", maze("corridor-goal.maze"), "--trials", "3",
                             "--runs", "2", "--csv", csv});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QStringList rows = lines(csv);
    ASSERT_EQ(rows.size(), 1 + 2 * 2 * 3 * 2); // runs x robots x trials x legs
    EXPECT_EQ(rows[0], "run,robot,trial,leg,steps,deadlocks,forced");
    QMap<QString, QStringList> perRobot; // "run,robot" -> "trial,leg" in the order written
    long deadlocks = 0;
    for (int i = 1; i < rows.size(); ++i) {
        const QStringList f = rows[i].split(',');
        ASSERT_EQ(f.size(), 7);
        perRobot[f[0] + "," + f[1]].append(f[2] + "," + f[3]);
        const int steps = f[4].toInt(), dl = f[5].toInt();
        EXPECT_GE(steps, f[1] == "1" ? 12 : 11); // the shortest path from the robot's home
        EXPECT_LE(dl, steps);
        deadlocks += dl;
    }
    ASSERT_EQ(perRobot.size(), 4);
    const QStringList expected{"1,forward", "1,back", "2,forward", "2,back", "3,forward", "3,back"};
    for (const QStringList& legs : perRobot)
        EXPECT_EQ(legs, expected);
    EXPECT_GT(deadlocks, 0); // they meet in the corridor
    EXPECT_TRUE(r.out.contains("robot2_steps\trobot2_deadlocks"));
    EXPECT_TRUE(r.out.contains("mode cooperative,")) << r.out.toStdString();
    EXPECT_TRUE(r.out.contains(" 2 robots,")) << r.out.toStdString();
}

// The CSV's last column through the real binary: `forced` counts the steps a deadlock rule took
// for a robot, `deadlocks` the paper's events only. Under --rules paper (the random-action rule on
// the paper's events) the two are the same step for step; under the project's yield rule the rule
// also forces steps that are no paper deadlock (pushes, planned moves); a robot alone has neither.
TEST(CooperativeCli, ForcedColumnCountsTheStepsOfTheDeadlockRule) {
    QTemporaryDir dir;
    const QString csv = dir.filePath("legs.csv");
    struct Sums {
        long steps = 0, deadlocks = 0, forced = 0, rowsDiffering = 0;
    };
    auto run = [&](QStringList extra) {
        QStringList args{"experiment",
                         "--maze",
                         maze("corridor-goal.maze"),
                         "--trials",
                         "2",
                         "--runs",
                         "2",
                         "--max-steps",
                         "20000",
                         "--csv",
                         csv};
        args += extra;
        const Result r = runCli(args);
        EXPECT_EQ(r.exitCode, 0) << r.err.toStdString();
        const QStringList rows = lines(csv);
        EXPECT_EQ(rows.value(0), "run,robot,trial,leg,steps,deadlocks,forced");
        Sums s;
        for (int i = 1; i < rows.size(); ++i) {
            const QStringList f = rows[i].split(',');
            EXPECT_EQ(f.size(), 7) << rows[i].toStdString();
            if (f.size() != 7) continue;
            const long steps = f[4].toLong(), dl = f[5].toLong(), forced = f[6].toLong();
            EXPECT_LE(dl, steps);
            EXPECT_LE(forced, steps);
            s.steps += steps;
            s.deadlocks += dl;
            s.forced += forced;
            s.rowsDiffering += dl != forced;
        }
        return s;
    };
    const Sums paper = run({"--robots", "3", "--rules", "paper"});
    EXPECT_GT(paper.deadlocks, 0);
    EXPECT_EQ(paper.rowsDiffering, 0); // forced == deadlocks on every row
    const Sums project = run({"--robots", "3"});
    EXPECT_GT(project.forced, 0);
    EXPECT_GT(project.rowsDiffering, 0);
    const Sums alone = run({"--mode", "symmetric"});
    EXPECT_GT(alone.steps, 0);
    EXPECT_EQ(alone.deadlocks, 0);
    EXPECT_EQ(alone.forced, 0);
}

TEST(CooperativeCli, TraceShowsLegalMovesAndTheDeadlockSteps) {
    QTemporaryDir dir;
    const QString trace = dir.filePath("trace.csv");
    for (const char* rule : {"yield", "random"}) {
        const Result r = runCli({"experiment", "--maze", maze("corridor-goal.maze"), "--robots",
                                 "3", "--trials", "2", "--deadlock", rule, "--trace", trace});
        ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
        const QStringList rows = lines(trace);
        ASSERT_GT(rows.size(), 1);
        EXPECT_EQ(rows[0], "run,tick,robot,row,col,action,next_row,next_col,kind");
        QMap<int, QPair<int, int>> last;  // robot -> where its last row left it
        QMap<int, QList<TraceRow>> ticks; // tick -> its rows
        int deadlockRows = 0;
        for (int i = 1; i < rows.size(); ++i) {
            const TraceRow t = parse(rows[i]);
            ticks[t.tick].append(t);
            EXPECT_TRUE(t.kind == "policy" || t.kind == "deadlock") << rows[i].toStdString();
            deadlockRows += t.kind == "deadlock";
            const int d = std::abs(t.nextRow - t.row) + std::abs(t.nextCol - t.col);
            if (t.action == "wait") {
                EXPECT_EQ(d, 0) << rows[i].toStdString();
            }
            EXPECT_LE(d, 1) << rows[i].toStdString();
            if (last.contains(t.robot)) {
                EXPECT_EQ(last[t.robot], qMakePair(t.row, t.col)) << rows[i].toStdString();
            }
            last[t.robot] = qMakePair(t.nextRow, t.nextCol);
        }
        EXPECT_GT(deadlockRows, 0) << rule;
        int previous = 0;
        for (auto it = ticks.begin(); it != ticks.end(); ++it) {
            EXPECT_EQ(it.key(), previous + 1); // every tick has rows until all robots finish
            previous = it.key();
            QSet<QPair<int, int>> cells;
            for (const TraceRow& t : it.value()) {
                EXPECT_FALSE(cells.contains(qMakePair(t.nextRow, t.nextCol)))
                    << rule << ": two robots in one cell at tick " << it.key();
                cells.insert(qMakePair(t.nextRow, t.nextCol));
                for (const TraceRow& u : it.value())
                    EXPECT_FALSE(u.robot != t.robot && u.nextRow == t.row && u.nextCol == t.col &&
                                 t.nextRow == u.row && t.nextCol == u.col)
                        << rule << ": swap at tick " << it.key();
            }
        }
    }
}

TEST(CooperativeCli, UnknownDeadlockRuleExitsTwo) {
    const Result r =
        runCli({"experiment", "--maze", maze("corridor-goal.maze"), "--deadlock", "push"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("--deadlock")) << r.err.toStdString();
}
