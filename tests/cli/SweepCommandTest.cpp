#include "support/CliProcess.h"

#include <QDir>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <QThread>
#include <gtest/gtest.h>

namespace {

QByteArray readAll(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

void write(const QString& path, const QByteArray& text) {
    QFile f(path);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write(text);
}

int runSweepCli(const QStringList& args, QString* err = nullptr) {
    const coopdyna::testing::CliResult r = coopdyna::testing::runCli(args, 300000);
    if (err) *err = r.err;
    return r.exitCode;
}

QByteArray config() {
    return QByteArray("{ \"mazes\": [\"") + COOPDYNA_MAZE_DIR +
           "/dyna-maze.maze\", {\"kind\": \"rooms\", \"rows\": 14, \"cols\": 14, \"seed\": 2}],\n"
           "  \"modes\": [\"symmetric\", \"cooperative\"], \"robots\": [1, 3],\n"
           "  \"planners\": [\"dyna-pi\", \"prioritized\"], \"trials\": 3, \"runs\": 4 }\n";
}

} // namespace

TEST(SweepCli, TidyCsvWithEveryParameterSameConfigSameFile) {
    QTemporaryDir dir;
    write(dir.filePath("s.json"), config());
    ASSERT_EQ(
        runSweepCli({"sweep", "--config", dir.filePath("s.json"), "--out", dir.filePath("a.csv")}),
        0);
    ASSERT_EQ(runSweepCli({"sweep", "--config", dir.filePath("s.json"), "--out",
                           dir.filePath("b.csv"), "--jobs", "1"}),
              0);
    const QByteArray a = readAll(dir.filePath("a.csv"));
    EXPECT_EQ(a, readAll(dir.filePath("b.csv"))); // thread count does not change the result
    const QList<QByteArray> rows = a.trimmed().split('\n');
    EXPECT_TRUE(rows[0].startsWith("job,maze,rows,cols,mode,planner,robots,"));
    // 2 mazes x (symmetric with 1 robot + cooperative with 1 and 3) x 2 planners x 4 runs = 48
    // jobs; legs: symmetric 1 robot 6, cooperative 1 robot 6, cooperative 3 robots 18 -> 30 per
    // maze, planner and run.
    EXPECT_EQ(rows.size() - 1, 2 * 2 * 4 * 30);
    EXPECT_FALSE(QFile::exists(dir.filePath("a.csv.progress")));
    // A finished sweep is not silently overwritten.
    QString err;
    EXPECT_EQ(
        runSweepCli({"sweep", "--config", dir.filePath("s.json"), "--out", dir.filePath("a.csv")},
                    &err),
        2);
    EXPECT_TRUE(err.contains("exists")) << err.toStdString();
}

TEST(SweepCli, ResumesAfterBeingKilled) {
    QTemporaryDir dir;
    write(dir.filePath("s.json"), config());
    ASSERT_EQ(runSweepCli(
                  {"sweep", "--config", dir.filePath("s.json"), "--out", dir.filePath("full.csv")}),
              0);

    QProcess p;
    p.start(COOPDYNA_CLI, {"sweep", "--config", dir.filePath("s.json"), "--out",
                           dir.filePath("cut.csv"), "--jobs", "1"});
    ASSERT_TRUE(p.waitForStarted());
    // Wait until some jobs, not all, are done, then kill it without warning.
    for (int i = 0; i < 2000 && readAll(dir.filePath("cut.csv.progress")).count(';') < 3; ++i)
        QThread::msleep(5);
    p.kill();
    p.waitForFinished();
    ASSERT_TRUE(QFile::exists(dir.filePath("cut.csv.progress")))
        << "the sweep finished before the kill";
    ASSERT_EQ(runSweepCli(
                  {"sweep", "--config", dir.filePath("s.json"), "--out", dir.filePath("cut.csv")}),
              0);
    EXPECT_EQ(readAll(dir.filePath("cut.csv")), readAll(dir.filePath("full.csv")));
}

TEST(SweepCli, BadConfigsNameTheProblem) {
    QTemporaryDir dir;
    QString err;
    write(dir.filePath("syntax.json"), "{ \"mazes\": [\n  \"x.maze\",, ]\n}");
    EXPECT_EQ(runSweepCli({"sweep", "--config", dir.filePath("syntax.json"), "--out",
                           dir.filePath("o.csv")},
                          &err),
              2);
    EXPECT_TRUE(err.contains("syntax.json:2:")) << err.toStdString();
    write(dir.filePath("key.json"), "{ \"mazes\": [], \"robotz\": 2 }");
    EXPECT_EQ(
        runSweepCli({"sweep", "--config", dir.filePath("key.json"), "--out", dir.filePath("o.csv")},
                    &err),
        2);
    EXPECT_TRUE(err.contains("unknown key 'robotz'")) << err.toStdString();
    write(dir.filePath("planner.json"), QByteArray("{ \"mazes\": [\"") + COOPDYNA_MAZE_DIR +
                                            "/dyna-maze.maze\"], \"planners\": \"astar\" }");
    EXPECT_EQ(runSweepCli({"sweep", "--config", dir.filePath("planner.json"), "--out",
                           dir.filePath("o.csv")},
                          &err),
              2);
    EXPECT_TRUE(err.contains("'astar'")) << err.toStdString();
    EXPECT_FALSE(QFile::exists(dir.filePath("o.csv")));
}
