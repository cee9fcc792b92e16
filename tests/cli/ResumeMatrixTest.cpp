// The resume matrix (issue 15): for every planner x deadlock rule x rules preset, a multi-robot
// `coopdyna-cli experiment` killed (SIGKILL) at several ticks and resumed each time ends with the
// CSV, the summary and the final checkpoint of the run that was never interrupted, byte for byte.
#include "support/CliProcess.h"
#include "support/FileBytes.h"

#include <QDir>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <algorithm>
#include <csignal>
#include <gtest/gtest.h>
#include <string>
#include <tuple>
#include <vector>

namespace {

struct Outcome {
    bool crashed = false;
    int code = -1; // the exit code, or the signal that ended it
    QByteArray out, err;
};

// Runs coopdyna-cli in `dir`, so that the file names the options hold (and the checkpoint keeps)
// are the same in every directory.
Outcome runIn(const QString& dir, const QStringList& args) {
    QProcess p;
    p.setWorkingDirectory(dir);
    p.start(QStringLiteral(COOPDYNA_CLI), args);
    Outcome o;
    if (!p.waitForFinished(120000)) {
        p.kill();
        p.waitForFinished(5000);
        o.err = "did not finish in 120 s";
        return o;
    }
    o.crashed = p.exitStatus() == QProcess::CrashExit;
    o.code = p.exitCode();
    o.out = p.readAllStandardOutput();
    o.err = p.readAllStandardError();
    return o;
}

// A checkpoint file without its second line (`options ...`, which names the reference's --trace).
QByteArray withoutOptionsLine(const QByteArray& checkpoint) {
    const qsizetype first = checkpoint.indexOf('\n');
    const qsizetype second = checkpoint.indexOf('\n', first + 1);
    if (first < 0 || second < 0) return checkpoint;
    return checkpoint.left(first + 1) + checkpoint.mid(second + 1);
}

struct Tick {
    int run = 0;
    long tick = 0;
    bool operator<(const Tick& o) const { return std::tie(run, tick) < std::tie(o.run, o.tick); }
    bool operator==(const Tick& o) const = default;
    QString text() const { return QString("%1:%2").arg(run).arg(tick); }
};

using Combination = std::tuple<const char*, const char*, const char*>; // planner, deadlock, rules

class ResumeMatrix : public ::testing::TestWithParam<Combination> {};

TEST_P(ResumeMatrix, AKilledRunResumedAgainAndAgainEndsAsTheUninterruptedRun) {
    const auto [planner, deadlock, rules] = GetParam();
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString ref = dir.filePath("ref"), killed = dir.filePath("killed");
    ASSERT_TRUE(QDir().mkpath(ref) && QDir().mkpath(killed));
    // Three robots meeting head-on in a one-cell corridor: the deadlock rule acts often; with
    // --max-steps 400 some legs are capped (and end their robot's run); with 10 planning steps
    // the prioritized planner's queue is seldom empty at the end of a tick.
    const QStringList base{"experiment",
                           "--maze",
                           coopdyna::testing::mazePath("corridor-pocket.maze"),
                           "--robots",
                           "3",
                           "--trials",
                           "3",
                           "--runs",
                           "2",
                           "--seed",
                           "7",
                           "--max-steps",
                           "400",
                           "--planning-steps",
                           "10",
                           "--rules",
                           rules,
                           "--planner",
                           planner,
                           "--deadlock",
                           deadlock,
                           "--csv",
                           "legs.csv",
                           "--checkpoint",
                           "run.ckpt"};

    // The uninterrupted run, with a trace that tells where the deadlock rule moved robots.
    const Outcome whole = runIn(ref, base + QStringList{"--trace", "trace.csv"});
    ASSERT_FALSE(whole.crashed);
    ASSERT_EQ(whole.code, 0) << whole.err.toStdString();
    std::vector<Tick> forced;
    Tick last;
    {
        const QStringList rows = coopdyna::testing::fileLines(ref + "/trace.csv");
        ASSERT_GT(rows.size(), 1);
        for (qsizetype i = 1; i < rows.size(); ++i) {
            const QStringList f = rows[i].split(',');
            ASSERT_EQ(f.size(), 9) << rows[i].toStdString();
            const Tick t{f[0].toInt(), f[1].toLong()};
            if (f[8] == "deadlock" && (forced.empty() || !(forced.back() == t)))
                forced.push_back(t);
            last = std::max(last, t);
        }
    }
    ASSERT_EQ(last.run, 2);
    // The comparison below means something only if the deadlock rule acted in both runs.
    ASSERT_GE(forced.size(), 6u) << "ticks with a move forced by the deadlock rule";
    ASSERT_EQ(forced.back().run, 2);
    ASSERT_EQ(forced.front().run, 1);

    // Kill ticks: the first tick the rule acted (its state is fresh then), the middle one of its
    // ticks and one late in run 2, in the middle of what the rule does; and ticks a third into run
    // 1, half-way through run 2 and just before the end, wherever the rule is. Each kill is
    // followed by a resume that is killed again at the next.
    long run1Ticks = 0;
    for (const Tick& t : forced)
        if (t.run == 1) run1Ticks = std::max(run1Ticks, t.tick);
    std::vector<Tick> kills{forced.front(),
                            forced[forced.size() / 2],
                            forced[forced.size() * 4 / 5],
                            Tick{1, std::max(1L, run1Ticks / 3)},
                            Tick{2, std::max(1L, last.tick / 2)},
                            Tick{2, std::max(1L, last.tick - 3)}};
    std::sort(kills.begin(), kills.end());
    kills.erase(std::unique(kills.begin(), kills.end()), kills.end());
    ASSERT_GE(kills.size(), 3u);

    for (std::size_t k = 0; k < kills.size(); ++k) {
        QStringList args = base;
        if (k > 0)
            args << "--resume"
                 << "run.ckpt";
        args << "--kill-at-tick" << kills[k].text();
        const Outcome o = runIn(killed, args);
        ASSERT_TRUE(o.crashed) << "kill " << kills[k].text().toStdString()
                               << " was not reached: " << o.err.toStdString();
        EXPECT_EQ(o.code, SIGKILL);
        const QByteArray checkpoint = coopdyna::testing::fileBytes(killed + "/run.ckpt");
        ASSERT_TRUE(checkpoint.contains("\nrun " + QByteArray::number(kills[k].run) + " tick " +
                                        QByteArray::number(static_cast<qlonglong>(kills[k].tick)) +
                                        " "))
            << "the checkpoint of tick " << kills[k].text().toStdString();
        // The rows written so far are the uninterrupted run's first rows.
        EXPECT_TRUE(coopdyna::testing::fileBytes(ref + "/legs.csv")
                        .startsWith(coopdyna::testing::fileBytes(killed + "/legs.csv")))
            << "after the kill at " << kills[k].text().toStdString();
    }
    const Outcome resumed = runIn(killed, base + QStringList{"--resume", "run.ckpt"});
    ASSERT_FALSE(resumed.crashed);
    ASSERT_EQ(resumed.code, 0) << resumed.err.toStdString();

    const QByteArray csv = coopdyna::testing::fileBytes(ref + "/legs.csv");
    ASSERT_GT(csv.count('\n'), 1 + 2 * 3);
    EXPECT_EQ(coopdyna::testing::fileBytes(killed + "/legs.csv"), csv) << "the legs CSV";
    EXPECT_EQ(resumed.out, whole.out) << "the summary";
    EXPECT_EQ(withoutOptionsLine(coopdyna::testing::fileBytes(killed + "/run.ckpt")),
              withoutOptionsLine(coopdyna::testing::fileBytes(ref + "/run.ckpt")))
        << "the final checkpoint (every robot's tables, map, queues and random streams, the "
           "deadlock rule's state)";
}

std::string combinationName(const ::testing::TestParamInfo<Combination>& info) {
    std::string name = std::string(std::get<0>(info.param)) + "_" + std::get<1>(info.param) + "_" +
                       std::get<2>(info.param);
    std::replace(name.begin(), name.end(), '-', '_');
    return name;
}

// Every value --planner, --deadlock and --rules accept.
INSTANTIATE_TEST_SUITE_P(EveryPlannerRuleAndPreset, ResumeMatrix,
                         ::testing::Combine(::testing::Values("dyna-pi", "dyna-q", "prioritized"),
                                            ::testing::Values("yield", "random"),
                                            ::testing::Values("project", "paper")),
                         combinationName);

} // namespace
