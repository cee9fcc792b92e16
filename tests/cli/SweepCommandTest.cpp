#include "support/CliProcess.h"

#include <QDir>
#include <QFile>
#include <QMap>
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

// A sweep config's "rules" key and its variants: the preset reaches every job (its rule columns),
// keys given override it, variants replace keys and are crossed, and the rows end with `forced`.
TEST(SweepCli, RulesPresetAndVariantsReachTheJobs) {
    QTemporaryDir dir;
    write(dir.filePath("r.json"),
          QByteArray("{ \"mazes\": [\"") + COOPDYNA_MAZE_DIR +
              "/dyna-maze.maze\"], \"modes\": \"symmetric\", \"robots\": 1, \"trials\": 1,\n"
              "  \"runs\": 2, \"planning-steps\": 5, \"max-steps\": 3000,\n"
              "  \"variants\": [[{\"label\": \"paper\", \"rules\": \"paper\"},\n"
              "                 {\"label\": \"project\", \"rules\": \"project\"}],\n"
              "                [{\"label\": \"as is\"},\n"
              "                 {\"label\": \"cost\", \"step-cost\": 0.05, \"sharing\": "
              "\"oriented\",\n"
              "                  \"policy-limit\": 5, \"mark-free-on-receipt\": \"on\",\n"
              "                  \"sweep-policy\": \"td\", \"free-space\": \"on\"}]] }\n");
    ASSERT_EQ(runSweepCli({"sweep", "--config", dir.filePath("r.json"), "--out",
                           dir.filePath("r.csv"), "--jobs", "1"}),
              0);
    const QList<QByteArray> rows = readAll(dir.filePath("r.csv")).trimmed().split('\n');
    const QList<QByteArray> header = rows[0].split(',');
    EXPECT_EQ(header.last(), "forced");
    auto column = [&](const QList<QByteArray>& row, const char* name) {
        return row.value(static_cast<int>(header.indexOf(name)));
    };
    ASSERT_EQ(rows.size(), 1 + 4 * 2 * 2); // 4 variants x 2 runs x 2 legs
    QMap<QByteArray, QByteArray> seen;     // variant -> its rule columns
    for (int i = 1; i < rows.size(); ++i) {
        const QList<QByteArray> r = rows[i].split(',');
        ASSERT_EQ(r.size(), header.size());
        seen[column(r, "variant")] =
            column(r, "step_cost") + " " + column(r, "policy_limit") + " " +
            column(r, "revisit_scale") + " " + column(r, "dead_ends") + " " + column(r, "sharing") +
            " " + column(r, "mark_free_on_receipt") + " " + column(r, "deadlock") + " " +
            column(r, "deadlock_events") + " " + column(r, "sweep_policy") + " " +
            column(r, "free_space");
    }
    EXPECT_EQ(seen.value("paper / as is"), "0 none 0 transform paper off random paper td off");
    EXPECT_EQ(seen.value("paper / cost"), "0.05 5 0 transform oriented on random paper td on");
    EXPECT_EQ(seen.value("project / as is"),
              "0.01 8 4 keep oriented on yield extended values auto");
    EXPECT_EQ(seen.value("project / cost"), "0.05 5 4 keep oriented on yield extended td on");
    // Bad rules are refused, naming the key.
    write(dir.filePath("bad.json"), QByteArray("{ \"mazes\": [\"") + COOPDYNA_MAZE_DIR +
                                        "/dyna-maze.maze\"], \"rules\": \"literal\" }\n");
    QString err;
    EXPECT_EQ(runSweepCli(
                  {"sweep", "--config", dir.filePath("bad.json"), "--out", dir.filePath("bad.csv")},
                  &err),
              2);
    EXPECT_TRUE(err.contains("rules: 'literal' is not paper or project")) << err.toStdString();
}

// "gamma": "auto" is `--gamma auto`, resolved per maze (6x9: 1 - 1/15; 14x14: 1 - 1/28); without
// the key a sweep keeps 0.9 under the project preset too.
TEST(SweepCli, GammaAutoIsResolvedPerMaze) {
    QTemporaryDir dir;
    const QByteArray mazes = QByteArray("{ \"mazes\": [\"") + COOPDYNA_MAZE_DIR +
                             "/dyna-maze.maze\", {\"kind\": \"rooms\", \"rows\": 14, \"cols\": "
                             "14, \"seed\": 2}], \"modes\": \"symmetric\", \"robots\": 1, "
                             "\"trials\": 1, \"planning-steps\": 5";
    write(dir.filePath("g.json"), mazes + ", \"gamma\": [\"auto\", 0.95] }\n");
    write(dir.filePath("d.json"), mazes + " }\n");
    ASSERT_EQ(runSweepCli({"sweep", "--config", dir.filePath("g.json"), "--out",
                           dir.filePath("g.csv"), "--jobs", "1"}),
              0);
    ASSERT_EQ(runSweepCli({"sweep", "--config", dir.filePath("d.json"), "--out",
                           dir.filePath("d.csv"), "--jobs", "1"}),
              0);
    auto gammas = [&](const QString& csv) {
        const QList<QByteArray> rows = readAll(csv).trimmed().split('\n');
        const int g = static_cast<int>(rows[0].split(',').indexOf("gamma"));
        const int rows_ = static_cast<int>(rows[0].split(',').indexOf("rows"));
        QMap<QByteArray, QList<QByteArray>> seen; // maze rows -> gammas in job order
        for (int i = 1; i < rows.size(); ++i) {
            const QList<QByteArray> r = rows[i].split(',');
            if (!seen[r[rows_]].contains(r[g])) seen[r[rows_]].append(r[g]);
        }
        return seen;
    };
    const auto withAuto = gammas(dir.filePath("g.csv"));
    EXPECT_EQ(withAuto.value("6"), (QList<QByteArray>{"0.933333", "0.95"}));
    EXPECT_EQ(withAuto.value("14"), (QList<QByteArray>{"0.964286", "0.95"}));
    const auto plain = gammas(dir.filePath("d.csv"));
    EXPECT_EQ(plain.value("6"), (QList<QByteArray>{"0.9"}));
    EXPECT_EQ(plain.value("14"), (QList<QByteArray>{"0.9"}));
}
