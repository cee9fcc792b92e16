// `coopdyna-cli replay` as a user runs it on sessions that `coopdyna-cli run --record` recorded on
// the simulated rig: verified, altered, torn, from before the format, exported and drawn.
#include "support/CliProcess.h"

#include <QDir>
#include <QFile>
#include <QImage>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <gtest/gtest.h>

using coopdyna::testing::CliResult;
using coopdyna::testing::mazePath;
using coopdyna::testing::runCli;

namespace {

QByteArray readAll(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

void writeAll(const QString& path, const QByteArray& bytes) {
    QFile f(path);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
    f.write(bytes);
}

// A session recorded on the simulated rig; returns its folder ("" on failure) and the decisions
// the run reported.
QString recordSession(const QTemporaryDir& dir, const QStringList& extra, long* decisions) {
    const QString session = dir.filePath("session");
    QStringList args = {
        "run",      "--rig",   "sim",      "--maze",   mazePath("corridor-goal.maze"),
        "--robots", "2",       "--trials", "2",        "--time-scale",
        "0",        "--poses", "truth",    "--record", session};
    args << extra;
    const CliResult r = runCli(args);
    EXPECT_EQ(r.exitCode, 0) << r.err.toStdString();
    const auto m = QRegularExpression(R"((\d+) decisions)").match(r.out);
    EXPECT_TRUE(m.hasMatch()) << r.out.toStdString();
    if (decisions) *decisions = m.captured(1).toLong();
    return r.exitCode == 0 ? session : QString();
}

} // namespace

TEST(ReplayCommand, ASimulatedRigSessionVerifiesEveryDecisionAndCheckpoint) {
    QTemporaryDir dir;
    long decisions = 0;
    const QString session = recordSession(dir, {}, &decisions);
    ASSERT_FALSE(session.isEmpty());
    const CliResult r = runCli({"replay", session, "--verify"});
    EXPECT_EQ(r.exitCode, 0) << r.err.toStdString();
    EXPECT_TRUE(
        r.out.contains(QStringLiteral("run 1 (rig): %1 decisions re-derived, ").arg(decisions)))
        << r.out.toStdString();
    const auto m = QRegularExpression(R"((\d+) checkpoints reproduced byte for byte)").match(r.out);
    ASSERT_TRUE(m.hasMatch()) << r.out.toStdString();
    EXPECT_GE(m.captured(1).toLong(), decisions / 100 + 1); // every 100 decisions and the end
}

// `--planning auto`: the hypothetical steps per decision depend on time, so the recording holds
// them (the planning thread's intervals, swapped in or discarded) and the replay re-makes them.
TEST(ReplayCommand, AnAutoPlanningSessionVerifiesThePlanningThatTimeDecided) {
    QTemporaryDir dir;
    long decisions = 0;
    const QString session = recordSession(
        dir, {"--planning", "auto", "--planning-steps", "20", "--planning-cap", "3000"},
        &decisions);
    ASSERT_FALSE(session.isEmpty());
    const QByteArray log = readAll(QDir(session).filePath("recording.log"));
    EXPECT_TRUE(log.contains("\ni ")) << "no planning interval recorded";
    const CliResult r = runCli({"replay", session, "--verify"});
    EXPECT_EQ(r.exitCode, 0) << r.err.toStdString();
    EXPECT_TRUE(r.out.contains(QStringLiteral("%1 decisions re-derived").arg(decisions)))
        << r.out.toStdString();
}

TEST(ReplayCommand, OneTransitionAlteredExitsOneNamingTheDecision) {
    QTemporaryDir dir;
    const QString session = recordSession(dir, {}, nullptr);
    ASSERT_FALSE(session.isEmpty());
    const QString log = QDir(session).filePath("recording.log");
    QByteArray bytes = readAll(log);
    // Decision 42's first robot: what it sensed turned from its outcome to another.
    const qsizetype line = bytes.indexOf("\nd 42 ");
    ASSERT_GE(line, 0);
    const qsizetype robot = bytes.indexOf(" 1:", line);
    const qsizetype outcome = bytes.indexOf(':', bytes.indexOf(':', robot + 3) + 1) + 1;
    bytes[outcome] = bytes[outcome] == 'm' ? 's' : 'm';
    writeAll(log, bytes);
    const CliResult r = runCli({"replay", session, "--verify"});
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_TRUE(r.err.contains("decision 42 (" + log + ":")) << r.err.toStdString();
    EXPECT_TRUE(r.err.contains("the moves differ: recorded '1:")) << r.err.toStdString();
}

TEST(ReplayCommand, ATornTailIsNoticedAndTheRestVerifies) {
    QTemporaryDir dir;
    const QString session = recordSession(dir, {}, nullptr);
    ASSERT_FALSE(session.isEmpty());
    const QString log = QDir(session).filePath("recording.log");
    const QByteArray bytes = readAll(log);
    writeAll(log, bytes.left(bytes.size() - 7)); // a crash while the last block was written
    const CliResult r = runCli({"replay", session, "--verify"});
    EXPECT_EQ(r.exitCode, 0) << r.err.toStdString();
    EXPECT_TRUE(r.err.contains("torn record")) << r.err.toStdString();
    EXPECT_EQ(readAll(log).size(), bytes.size() - 7); // replay changes nothing
}

TEST(ReplayCommand, AMalformedRecordingIsRefusedNamingFileLineAndColumn) {
    QTemporaryDir dir;
    const QString session = recordSession(dir, {}, nullptr);
    ASSERT_FALSE(session.isEmpty());
    const QString log = QDir(session).filePath("recording.log");
    QByteArray bytes = readAll(log);
    bytes.replace("\nd 3 ", "\nd three ");
    writeAll(log, bytes);
    const CliResult r = runCli({"replay", session, "--verify"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(
        QRegularExpression(QRegularExpression::escape(log) + R"(:\d+:3: bad decision 'three')")
            .match(r.err)
            .hasMatch())
        << r.err.toStdString();
}

TEST(ReplayCommand, ASessionFromBeforeTheFormatOpensWithANotice) {
    QTemporaryDir dir;
    const QString session = recordSession(dir, {}, nullptr);
    ASSERT_FALSE(session.isEmpty());
    ASSERT_TRUE(QFile::remove(QDir(session).filePath("recording.log")));
    CliResult r = runCli({"replay", session, "--export-tables", dir.filePath("tables")});
    EXPECT_EQ(r.exitCode, 0) << r.err.toStdString();
    EXPECT_TRUE(r.err.contains("was recorded before the replay format")) << r.err.toStdString();
    EXPECT_TRUE(r.out.contains("at its last checkpoint")) << r.out.toStdString();
    EXPECT_TRUE(QFile::exists(dir.filePath("tables/robot-2.csv")));
    r = runCli({"replay", session, "--verify"});
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_TRUE(r.err.contains("nothing to verify")) << r.err.toStdString();
}

// The tables at a moment are the team's there: at the end, the team's state is the recording's
// last checkpoint, byte for byte; one row per cell per robot; the snapshot is drawn.
TEST(ReplayCommand, TablesAndSnapshotAtAMomentAreTheTeamsThere) {
    QTemporaryDir dir;
    const QString session = recordSession(dir, {}, nullptr);
    ASSERT_FALSE(session.isEmpty());
    const QString tables = dir.filePath("end");
    CliResult r = runCli({"replay", session, "--at", "end", "--export-tables", tables});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QByteArray log = readAll(QDir(session).filePath("recording.log"));
    const qsizetype block = log.lastIndexOf("\nc ");
    const QList<QByteArray> header =
        log.mid(block + 1, log.indexOf('\n', block + 1) - block - 1).split(' ');
    ASSERT_EQ(header.size(), 3);
    const QByteArray last = log.mid(log.indexOf('\n', block + 1) + 1, header[2].toLongLong());
    EXPECT_EQ(readAll(tables + "/team-checkpoint.txt"), last);
    const QList<QByteArray> rows = readAll(tables + "/robot-1.csv").split('\n');
    EXPECT_EQ(rows.front(), "row,col,knowledge,w_up,w_right,w_down,w_left,v_forward,v_back");
    EXPECT_EQ(rows.size(), 1 + 3 * 12 + 1); // the header, 3x12 cells, the last newline

    const QString png = dir.filePath("at.png");
    r = runCli({"replay", session, "--at", "2:3", "--snapshot", png, "--size", "320"});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QImage image(png);
    ASSERT_EQ(image.size(), QSize(320, 320));
    r = runCli({"replay", session, "--at", "9:1", "--snapshot", png});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("no decision 1 in trial 9")) << r.err.toStdString();
}

TEST(ReplayCommand, AVideoHasAFramePerDecisionFromTo) {
    QTemporaryDir dir;
    const QString session = recordSession(dir, {}, nullptr);
    ASSERT_FALSE(session.isEmpty());
    const QString video = dir.filePath("trial.mp4");
    const CliResult r =
        runCli({"replay", session, "--video", video, "--from", "5", "--to", "24", "--size", "200"});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    EXPECT_TRUE(r.out.contains(video + ": 20 frames (decisions 5 to 24)")) << r.out.toStdString();
    EXPECT_GT(QFile(video).size(), 1000);
}
