#include "support/CliProcess.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QProcess>
#include <QProcessEnvironment>
#include <QSet>
#include <QTemporaryDir>
#include <QThread>
#include <gtest/gtest.h>

namespace {

using coopdyna::testing::CliResult;
using coopdyna::testing::runCli;

QByteArray bytesOf(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

void writeText(const QString& path, const QByteArray& text) {
    QFile f(path);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write(text);
}

// 2 mazes x robots 1, 2 x `runs` runs: 12 jobs with 3 runs.
QByteArray shardConfig(int runs = 3, int trials = 2) {
    return QByteArray("{ \"mazes\": [\"") + COOPDYNA_MAZE_DIR +
           "/dyna-maze.maze\", {\"kind\": \"rooms\", \"rows\": 10, \"cols\": 10, \"seed\": 2}],\n"
           "  \"robots\": [1, 2], \"trials\": " +
           QByteArray::number(trials) + ", \"runs\": " + QByteArray::number(runs) + " }\n";
}

// The job numbers of a sweep CSV's rows, once each.
QSet<int> jobNumbers(const QByteArray& csv) {
    QSet<int> jobs;
    const QList<QByteArray> lines = csv.split('\n');
    for (int i = 1; i < lines.size(); ++i)
        if (!lines[i].isEmpty()) jobs.insert(lines[i].left(lines[i].indexOf(',')).toInt());
    return jobs;
}

// A sweep run (the whole plan, or a shard) that must succeed.
void runSweep(const QString& cfg, const QString& out, const QStringList& more = {}) {
    const CliResult r =
        runCli(QStringList{"sweep", "--config", cfg, "--out", out, "--jobs", "2"} + more, 300000);
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
}

// Shards 1..n of `cfg` into DIR/NAME-i.csv.
void runShards(const QTemporaryDir& dir, const QString& cfg, const QString& name, int n) {
    for (int i = 1; i <= n; ++i)
        runSweep(cfg, dir.filePath(name + QString("-%1.csv").arg(i)),
                 {"--shard", QString("%1/%2").arg(i).arg(n)});
}

// Copies a shard's CSV and its identity file under a new name.
void copyShard(const QString& from, const QString& to) {
    ASSERT_TRUE(QFile::copy(from, to));
    ASSERT_TRUE(QFile::copy(from + ".shard", to + ".shard"));
}

// `sweep merge` that must refuse with exit 2, an error containing `expected`, and no file.
void expectMergeRefused(const QTemporaryDir& dir, const QStringList& files,
                        const QString& expected) {
    const QString out = dir.filePath("refused.csv");
    const CliResult r = runCli(QStringList{"sweep", "merge", "--out", out} + files);
    EXPECT_EQ(r.exitCode, 2) << r.err.toStdString();
    EXPECT_TRUE(r.err.contains(expected))
        << "expected '" << expected.toStdString() << "' in: " << r.err.toStdString();
    EXPECT_FALSE(QFile::exists(out));
}

} // namespace

TEST(SweepShards, PartitionIsJobIndexModNAndTheMergeIsTheOneMachineFile) {
    QTemporaryDir dir;
    const QString cfg = dir.filePath("s.json");
    writeText(cfg, shardConfig());
    runSweep(cfg, dir.filePath("full.csv"));
    const QByteArray full = bytesOf(dir.filePath("full.csv"));
    ASSERT_EQ(jobNumbers(full).size(), 12);
    runShards(dir, cfg, "shard", 3);

    QByteArray fingerprint;
    for (int i = 1; i <= 3; ++i) {
        const QString csv = dir.filePath(QString("shard-%1.csv").arg(i));
        const QByteArray text = bytesOf(csv);
        EXPECT_EQ(text.left(text.indexOf('\n')), full.left(full.indexOf('\n'))); // same columns
        QSet<int> expected;
        for (int job = i - 1; job < 12; job += 3)
            expected.insert(job);
        EXPECT_EQ(jobNumbers(text), expected) << "shard " << i;
        EXPECT_FALSE(QFile::exists(csv + ".progress"));
        const QList<QByteArray> id = bytesOf(csv + ".shard").split('\n');
        ASSERT_GE(id.size(), 5);
        EXPECT_EQ(id[0], "coopdyna-cli sweep shard");
        EXPECT_EQ(id[2], QString("shard %1/3").arg(i).toUtf8());
        EXPECT_EQ(id[3], "plan-jobs 12");
        if (i == 1) fingerprint = id[1];
        EXPECT_EQ(id[1], fingerprint); // one plan
    }
    // In any order.
    const CliResult r =
        runCli({"sweep", "merge", "--out", dir.filePath("merged.csv"), dir.filePath("shard-3.csv"),
                dir.filePath("shard-1.csv"), dir.filePath("shard-2.csv")});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    EXPECT_EQ(bytesOf(dir.filePath("merged.csv")), full);
    EXPECT_FALSE(QFile::exists(dir.filePath("merged.csv.shard")));
    // One shard of one is the whole plan, too.
    runSweep(cfg, dir.filePath("one-1.csv"), {"--shard", "1/1"});
    ASSERT_EQ(
        runCli({"sweep", "merge", "--out", dir.filePath("merged1.csv"), dir.filePath("one-1.csv")})
            .exitCode,
        0);
    EXPECT_EQ(bytesOf(dir.filePath("merged1.csv")), full);
}

TEST(SweepShards, AShardResumesAfterBeingKilled) {
    QTemporaryDir dir;
    const QString cfg = dir.filePath("s.json");
    writeText(cfg, shardConfig(10, 3)); // 40 jobs, 20 in shard 2/2
    runSweep(cfg, dir.filePath("whole-2.csv"), {"--shard", "2/2"});

    const QString cut = dir.filePath("cut-2.csv");
    QProcess p;
    p.start(COOPDYNA_CLI,
            {"sweep", "--config", cfg, "--out", cut, "--jobs", "1", "--shard", "2/2"});
    ASSERT_TRUE(p.waitForStarted());
    for (int i = 0; i < 4000 && bytesOf(cut + ".progress").count(';') < 2; ++i)
        QThread::msleep(5);
    p.kill(); // SIGKILL
    p.waitForFinished();
    ASSERT_TRUE(QFile::exists(cut + ".progress")) << "the shard finished before the kill";
    // Merging it now is refused: it is unfinished.
    QFile::remove(dir.filePath("whole-1.csv"));
    runSweep(cfg, dir.filePath("whole-1.csv"), {"--shard", "1/2"});
    expectMergeRefused(dir, {dir.filePath("whole-1.csv"), cut},
                       "cut-2.csv: shard 2/2 is unfinished");
    // Another shard's command does not take it over.
    const CliResult other =
        runCli({"sweep", "--config", cfg, "--out", cut, "--jobs", "1", "--shard", "1/2"});
    EXPECT_EQ(other.exitCode, 2);
    EXPECT_TRUE(other.err.contains("different sweep config or shard")) << other.err.toStdString();
    // The same command again finishes it.
    runSweep(cfg, cut, {"--shard", "2/2"});
    EXPECT_EQ(bytesOf(cut), bytesOf(dir.filePath("whole-2.csv")));
    EXPECT_EQ(bytesOf(cut + ".shard"), bytesOf(dir.filePath("whole-2.csv.shard")));
}

TEST(SweepShards, MergeRefusesWhatIsNotOneWholePlanAndWritesNothing) {
    QTemporaryDir dir;
    const QString cfg = dir.filePath("s.json");
    writeText(cfg, shardConfig());
    runShards(dir, cfg, "a", 3);
    const QString a1 = dir.filePath("a-1.csv"), a2 = dir.filePath("a-2.csv"),
                  a3 = dir.filePath("a-3.csv");

    expectMergeRefused(dir, {a1, a3}, "shard 2 of 3 missing");
    expectMergeRefused(dir, {a2}, "shards 1, 3 of 3 missing");
    expectMergeRefused(dir, {a1, a2, a2, a3}, "are both shard 2/3");
    copyShard(a2, dir.filePath("copy-2.csv"));
    expectMergeRefused(dir, {a1, a2, a3, dir.filePath("copy-2.csv")}, "are both shard 2/3");

    // Shards of another plan (one more run per combination).
    writeText(dir.filePath("other.json"), shardConfig(4));
    runSweep(dir.filePath("other.json"), dir.filePath("b-2.csv"), {"--shard", "2/3"});
    expectMergeRefused(dir, {a1, dir.filePath("b-2.csv"), a3},
                       "b-2.csv: shard 2/3 of a different plan");
    // The same plan cut in another number of shards is another partition.
    runSweep(cfg, dir.filePath("c-2.csv"), {"--shard", "2/4"});
    expectMergeRefused(dir, {a1, dir.filePath("c-2.csv"), a3}, "of a different plan");

    // A shard with a job's rows missing (shard 2/3 holds jobs 1, 4, 7, 10).
    const QList<QByteArray> lines = bytesOf(a2).split('\n');
    QByteArray cut, stray;
    for (const QByteArray& line : lines)
        if (!line.startsWith("4,") && !line.isEmpty()) cut += line + "\n";
    stray = bytesOf(a2) + bytesOf(a1).split('\n')[1] + "\n"; // a row of job 0
    copyShard(a2, dir.filePath("cut-2.csv"));
    writeText(dir.filePath("cut-2.csv"), cut);
    expectMergeRefused(dir, {a1, dir.filePath("cut-2.csv"), a3},
                       "shard 2/3 lacks 1 of its 4 jobs (4)");
    copyShard(a2, dir.filePath("stray-2.csv"));
    writeText(dir.filePath("stray-2.csv"), stray);
    expectMergeRefused(dir, {a1, dir.filePath("stray-2.csv"), a3}, "job 0 is not in shard 2/3");
    copyShard(a2, dir.filePath("torn-2.csv"));
    writeText(dir.filePath("torn-2.csv"), bytesOf(a2).chopped(3));
    expectMergeRefused(dir, {a1, dir.filePath("torn-2.csv"), a3}, "cut off");

    copyShard(a2, dir.filePath("cols-2.csv"));
    writeText(dir.filePath("cols-2.csv"),
              "job,other\n" + bytesOf(a2).mid(bytesOf(a2).indexOf('\n') + 1));
    expectMergeRefused(dir, {a1, dir.filePath("cols-2.csv"), a3},
                       "cols-2.csv:1:1: its columns differ");

    // An unfinished shard (its progress file is still there).
    copyShard(a2, dir.filePath("busy-2.csv"));
    writeText(dir.filePath("busy-2.csv.progress"), "fingerprint x shard 2/3\n");
    expectMergeRefused(dir, {a1, dir.filePath("busy-2.csv"), a3},
                       "busy-2.csv: shard 2/3 is unfinished");

    // Not a shard at all, or a damaged identity file.
    runSweep(cfg, dir.filePath("full.csv"));
    expectMergeRefused(dir, {dir.filePath("full.csv")}, "no full.csv.shard beside it");
    copyShard(a2, dir.filePath("bad-2.csv"));
    writeText(dir.filePath("bad-2.csv.shard"),
              bytesOf(a2 + ".shard").replace("shard 2/3", "shard 4/3"));
    expectMergeRefused(dir, {a1, dir.filePath("bad-2.csv"), a3}, "bad-2.csv.shard:3:7:");
    expectMergeRefused(dir, {a1, dir.filePath("none.csv"), a3}, "none.csv: no such file");
    expectMergeRefused(dir, {}, "give the shards");

    // An existing output is not overwritten; the whole set merges.
    writeText(dir.filePath("taken.csv"), "mine\n");
    const CliResult taken =
        runCli({"sweep", "merge", "--out", dir.filePath("taken.csv"), a1, a2, a3});
    EXPECT_EQ(taken.exitCode, 2);
    EXPECT_EQ(bytesOf(dir.filePath("taken.csv")), "mine\n");
    const CliResult ok = runCli({"sweep", "merge", "--out", dir.filePath("ok.csv"), a1, a2, a3});
    EXPECT_EQ(ok.exitCode, 0) << ok.err.toStdString();
    EXPECT_EQ(bytesOf(dir.filePath("ok.csv")), bytesOf(dir.filePath("full.csv")));
}

TEST(SweepShards, BadShardOptionsAreRefused) {
    QTemporaryDir dir;
    const QString cfg = dir.filePath("s.json");
    writeText(cfg, shardConfig());
    const QString out = dir.filePath("o.csv");
    for (const auto& [shard, expected] :
         std::vector<std::pair<QString, QString>>{{"0/3", "I must be in 1..N"},
                                                  {"4/3", "I must be in 1..N"},
                                                  {"2", "is not I/N"},
                                                  {"a/b", "is not I/N"},
                                                  {"13/13", "the plan has only 12 jobs"}}) {
        const CliResult r = runCli({"sweep", "--config", cfg, "--out", out, "--shard", shard});
        EXPECT_EQ(r.exitCode, 2) << shard.toStdString();
        EXPECT_TRUE(r.err.contains(expected)) << r.err.toStdString();
        EXPECT_FALSE(QFile::exists(out));
        EXPECT_FALSE(QFile::exists(out + ".shard"));
    }
}

// The written array, its tasks run as Slurm would run them (the variables Slurm sets), from
// another working directory; the real cluster's test is scripts/test-slurm.sh.
TEST(SweepSlurm, TheArrayScriptsRunTheShardsAndMergeIntoTheOneMachineFile) {
    QTemporaryDir dir, elsewhere;
    const QString cfg = dir.filePath("s.json");
    writeText(cfg, shardConfig());
    runSweep(cfg, dir.filePath("full.csv"));
    const QString d = dir.filePath("cluster/study");
    const CliResult r =
        runCli({"sweep", "slurm", "--config", cfg, "--shards", "3", "--out-dir", d, "--partition",
                "short", "--time", "00:30:00", "--cpus-per-task", "2"});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    EXPECT_TRUE(r.out.contains("\nsbatch " + d + "/sweep.sbatch\n")) << r.out.toStdString();
    EXPECT_TRUE(r.out.contains("12 jobs")) << r.out.toStdString();
    const QString sbatch = QString::fromUtf8(bytesOf(d + "/sweep.sbatch"));
    for (const QString& line :
         {QString("#SBATCH --array=1-3\n"), QString("#SBATCH --cpus-per-task=2\n"),
          QString("#SBATCH --partition=short\n"), QString("#SBATCH --time=00:30:00\n"),
          QString("#SBATCH --output=" + d + "/slurm-%A_%a.out\n"),
          "exec '" + QFileInfo(COOPDYNA_CLI).canonicalFilePath() + "' sweep --config '" + cfg +
              "' --shard \"$shard/3\" --jobs \"${SLURM_CPUS_PER_TASK:-1}\" --out \"$out\"\n"})
        EXPECT_TRUE(sbatch.contains(line)) << line.toStdString() << " not in:\n"
                                           << sbatch.toStdString();
    EXPECT_TRUE(QFileInfo(d + "/merge.sh").isExecutable());

    auto runScript = [&](const QString& script, int task) {
        QProcess p;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert("SLURM_ARRAY_TASK_ID", QString::number(task));
        env.insert("SLURM_CPUS_PER_TASK", "1");
        p.setProcessEnvironment(env);
        p.setWorkingDirectory(elsewhere.path());
        p.start("bash", {script});
        EXPECT_TRUE(p.waitForFinished(300000));
        return std::make_pair(
            p.exitCode(), QString::fromUtf8(p.readAllStandardOutput() + p.readAllStandardError()));
    };
    // The merge before the tasks ran: refused, nothing written.
    EXPECT_EQ(runScript(d + "/merge.sh", 0).first, 2);
    for (int task = 1; task <= 3; ++task)
        EXPECT_EQ(runScript(d + "/sweep.sbatch", task).first, 0);
    // Submitted again, a finished task exits at once.
    const auto again = runScript(d + "/sweep.sbatch", 2);
    EXPECT_EQ(again.first, 0);
    EXPECT_TRUE(again.second.contains("shard 2/3: " + d + "/shard-2.csv is complete"))
        << again.second.toStdString();
    const auto merged = runScript(d + "/merge.sh", 0);
    ASSERT_EQ(merged.first, 0) << merged.second.toStdString();
    EXPECT_EQ(bytesOf(d + "/sweep.csv"), bytesOf(dir.filePath("full.csv")));
}

TEST(SweepSlurm, BadOptionsAreRefused) {
    QTemporaryDir dir;
    const QString cfg = dir.filePath("s.json");
    writeText(cfg, shardConfig());
    const QString d = dir.filePath("d");
    for (const auto& [more, expected] : std::vector<std::pair<QStringList, QString>>{
             {{"--shards", "13"}, "the plan has only 12 jobs"},
             {{"--shards", "0"}, "--shards"},
             {{"--shards", "2", "--time", "90min"}, "--time: '90min' is not HH:MM:SS"},
             {{"--shards", "2", "--time", "1:75:00"}, "--time"},
             {{"--shards", "2", "--partition", "a b"}, "--partition"},
             {{"--shards", "2", "--cpus-per-task", "0"}, "--cpus-per-task"},
             {{}, "--shards is required"}}) {
        const CliResult r =
            runCli(QStringList{"sweep", "slurm", "--config", cfg, "--out-dir", d} + more);
        EXPECT_EQ(r.exitCode, 2) << more.join(' ').toStdString();
        EXPECT_TRUE(r.err.contains(expected)) << r.err.toStdString();
        EXPECT_FALSE(QFile::exists(d));
    }
    const CliResult r = runCli({"sweep", "slurm", "--config", cfg, "--shards", "2", "--out-dir",
                                dir.filePath("my study")});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("#SBATCH")) << r.err.toStdString();

    // A folder that holds shards of another plan or partition is refused; of this one, reused.
    const QString used = dir.filePath("used");
    ASSERT_EQ(
        runCli({"sweep", "slurm", "--config", cfg, "--shards", "2", "--out-dir", used}).exitCode,
        0);
    runSweep(cfg, used + "/shard-1.csv", {"--shard", "1/2"});
    EXPECT_EQ(
        runCli({"sweep", "slurm", "--config", cfg, "--shards", "2", "--out-dir", used}).exitCode,
        0);
    const CliResult other =
        runCli({"sweep", "slurm", "--config", cfg, "--shards", "3", "--out-dir", used});
    EXPECT_EQ(other.exitCode, 2);
    EXPECT_TRUE(other.err.contains("shard-1.csv: shard 1/2 of " + cfg + ", not of this plan in 3"))
        << other.err.toStdString();
}
