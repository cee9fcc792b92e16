// Crash safety of `coopdyna-cli experiment` (issue 7): SIGKILL mid-run leaves a CSV of whole rows
// and a checkpoint that parses; `--resume` finishes the run with the same CSV and summary as a run
// that was never interrupted. Also: a resume with other options is refused and changes nothing.
#include <QDir>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <QTest>
#include <gtest/gtest.h>

using namespace std::chrono_literals;

namespace {

const QString kMaze = QStringLiteral(COOPDYNA_MAZE_DIR "/dyna-maze.maze");

QStringList experimentArgs(const QString& csv) {
    return {"experiment", "--maze", kMaze,    "--robots", "2",     "--trials", "30",
            "--runs",     "3",      "--seed", "11",       "--csv", csv};
}

struct Result {
    int exitCode = -1;
    QByteArray out, err;
};

Result runCli(const QStringList& args) {
    QProcess p;
    p.start(QStringLiteral(COOPDYNA_CLI), args);
    if (!p.waitForFinished(120000)) p.kill();
    return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1, p.readAllStandardOutput(),
            p.readAllStandardError()};
}

QByteArray readAll(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

long completeLines(const QByteArray& text) {
    return text.count('\n');
}

} // namespace

TEST(ExperimentCrash, AKilledRunResumesFromItsCheckpointToTheUninterruptedResult) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString refCsv = dir.filePath("ref.csv"), csv = dir.filePath("legs.csv"),
                  ck = dir.filePath("run.ckpt");
    const Result ref = runCli(experimentArgs(refCsv));
    ASSERT_EQ(ref.exitCode, 0) << ref.err.toStdString();
    const QByteArray expected = readAll(refCsv);
    const long totalRows = completeLines(expected) - 1;
    ASSERT_EQ(totalRows, 3 * 2 * 30 * 2) << "3 runs x 2 robots x 30 trials x 2 legs";

    QProcess victim;
    victim.start(QStringLiteral(COOPDYNA_CLI), experimentArgs(csv) << "--checkpoint" << ck);
    ASSERT_TRUE(victim.waitForStarted(10000));
    // Kill it once it is well into the second run (rows of run 1 are 120).
    ASSERT_TRUE(QTest::qWaitFor([&] { return completeLines(readAll(csv)) > 1 + 150; }, 60000));
    ASSERT_EQ(victim.state(), QProcess::Running) << "the run must still be going when it is killed";
    victim.kill(); // SIGKILL
    ASSERT_TRUE(victim.waitForFinished(10000));
    EXPECT_EQ(victim.exitStatus(), QProcess::CrashExit);

    // Every file parses: the CSV is whole rows only, and is a prefix of the uninterrupted run's.
    const QByteArray partial = readAll(csv);
    ASSERT_TRUE(partial.endsWith('\n')) << "no torn last line";
    EXPECT_LT(completeLines(partial) - 1, totalRows);
    EXPECT_TRUE(expected.startsWith(partial));
    const QByteArray checkpoint = readAll(ck);
    ASSERT_TRUE(checkpoint.startsWith("coopdyna experiment checkpoint 2\noptions "))
        << checkpoint.left(80).toStdString();
    EXPECT_TRUE(QDir(dir.path()).entryList(QDir::Files).filter(".ckpt.").isEmpty())
        << "no stray temporary file";

    // A torn row on top (as a kill during a write could leave): the resume cuts it off.
    {
        QFile f(csv);
        ASSERT_TRUE(f.open(QIODevice::Append));
        f.write("2,1,17,for");
    }
    // Resuming with other options is refused and changes nothing.
    const QByteArray before = readAll(csv);
    const Result wrong = runCli(QStringList(experimentArgs(csv)) << "--seed"
                                                                 << "12"
                                                                 << "--resume" << ck);
    EXPECT_EQ(wrong.exitCode, 2);
    EXPECT_TRUE(wrong.err.contains("other options")) << wrong.err.toStdString();
    EXPECT_EQ(readAll(csv), before);
    EXPECT_EQ(readAll(ck), checkpoint);

    const Result resumed = runCli(experimentArgs(csv) << "--resume" << ck);
    ASSERT_EQ(resumed.exitCode, 0) << resumed.err.toStdString();
    EXPECT_EQ(readAll(csv), expected) << "the finished CSV equals the uninterrupted run's";
    EXPECT_EQ(resumed.out, ref.out) << "and so does the summary";
}

TEST(ExperimentCrash, ABadCheckpointIsRefusedWithItsPosition) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString ck = dir.filePath("bad.ckpt");
    QFile f(ck);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write("coopdyna experiment checkpoint 2\noptions x\nrun zero\n");
    f.close();
    const Result r = runCli(
        QStringList{"experiment", "--maze", kMaze, "--resume", ck, "--csv", dir.filePath("c.csv")});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains(ck.toUtf8() + ":")) << r.err.toStdString();
    // A checkpoint of format 1 (an older coopdyna: no deadlock-rule state, no planner queue) is
    // refused, naming the file, and the CSV is not touched.
    const QString old = dir.filePath("old.ckpt"), csv = dir.filePath("old.csv");
    {
        QFile o(old), c(csv);
        ASSERT_TRUE(o.open(QIODevice::WriteOnly) && c.open(QIODevice::WriteOnly));
        o.write("coopdyna experiment checkpoint 1\noptions x\nrun 1\ncsv_rows 0\n"
                "coopdyna-checkpoint 1\n");
        c.write("run,robot,trial,leg,steps,deadlocks,forced\n1,1,1,forward,3");
    }
    const QByteArray csvBefore = readAll(csv);
    const Result v1 =
        runCli(QStringList{"experiment", "--maze", kMaze, "--resume", old, "--csv", csv});
    EXPECT_EQ(v1.exitCode, 2);
    EXPECT_TRUE(v1.err.contains(old.toUtf8() + ":1:32: format 1, written by an older coopdyna"))
        << v1.err.toStdString();
    EXPECT_TRUE(v1.err.contains("start the run again")) << v1.err.toStdString();
    EXPECT_EQ(readAll(csv), csvBefore);
}
