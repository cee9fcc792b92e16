#include "cli/SweepCluster.h"

#include "cli/CliSupport.h"
#include "cli/SweepPlan.h"

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QRegularExpression>
#include <QSaveFile>
#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <vector>

namespace coopdyna::cli {

namespace {

std::string str(const QString& s) {
    return s.toStdString();
}

// "1, 5, 9" (at most `max` numbers, then "and K more").
std::string numberList(const std::vector<int>& numbers, std::size_t max = 10) {
    std::string out;
    for (std::size_t i = 0; i < numbers.size() && i < max; ++i)
        out += (i ? ", " : "") + std::to_string(numbers[i]);
    if (numbers.size() > max) out += " and " + std::to_string(numbers.size() - max) + " more";
    return out;
}

// A word for a shell: single-quoted.
QString shellQuote(const QString& s) {
    QString q = s;
    q.replace("'", "'\\''");
    return "'" + q + "'";
}

bool writeFileAtomically(const QString& path, const QByteArray& text, bool executable) {
    QSaveFile f(path);
    if (!f.open(QIODevice::WriteOnly)) return false;
    f.write(text);
    if (!f.commit()) return false;
    if (executable)
        QFile::setPermissions(path, QFile::permissions(path) | QFileDevice::ExeOwner |
                                        QFileDevice::ExeGroup | QFileDevice::ExeOther);
    return true;
}

} // namespace

SweepShard parseSweepShard(const QString& text, const char* option) {
    static const QRegularExpression form("^([0-9]{1,9})/([0-9]{1,9})$");
    const QRegularExpressionMatch m = form.match(text);
    const std::string what = std::string("--") + option + ": '" + str(text) + "'";
    if (!m.hasMatch()) throw BadInput(what + " is not I/N (shard I of N, e.g. 2/8)");
    SweepShard s{m.captured(1).toInt(), m.captured(2).toInt()};
    if (s.count < 1 || s.index < 1 || s.index > s.count)
        throw BadInput(what + ": I must be in 1..N");
    return s;
}

QString shardIdentityPath(const QString& csv) {
    return csv + ".shard";
}

QByteArray shardIdentityText(const ShardIdentity& id) {
    return "coopdyna-cli sweep shard\nfingerprint " + id.fingerprint + "\nshard " +
           id.shard.text().toUtf8() + "\nplan-jobs " + QByteArray::number(id.planJobs) +
           "\nconfig " + id.config.toUtf8() + "\n";
}

ShardIdentity readShardIdentity(const QString& csv) {
    const QString path = shardIdentityPath(csv);
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly))
        throw BadInput(str(csv) + ": no " + str(QFileInfo(path).fileName()) +
                       " beside it, so not a shard written by `sweep --shard I/N`");
    const QList<QByteArray> lines = f.readAll().split('\n');
    auto at = [&](int line, int col, const std::string& what) {
        return BadInput(str(path) + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " +
                        what);
    };
    auto value = [&](int i, const QByteArray& key) {
        if (i >= lines.size() || !lines[i].startsWith(key + " "))
            throw at(i + 1, 1, "expected '" + key.toStdString() + " ...'");
        return lines[i].mid(key.size() + 1);
    };
    if (lines.isEmpty() || lines[0] != "coopdyna-cli sweep shard")
        throw at(1, 1, "not a sweep shard's identity (expected 'coopdyna-cli sweep shard')");
    ShardIdentity id;
    id.fingerprint = value(1, "fingerprint");
    static const QRegularExpression hex("^[0-9a-f]{64}$");
    if (!hex.match(QString::fromLatin1(id.fingerprint)).hasMatch())
        throw at(2, 13, "not a plan fingerprint (64 hex digits)");
    try {
        id.shard = parseSweepShard(QString::fromLatin1(value(2, "shard")), "shard");
    } catch (const BadInput& e) {
        throw at(3, 7, e.what());
    }
    bool ok = false;
    id.planJobs = value(3, "plan-jobs").toInt(&ok);
    if (!ok || id.planJobs < id.shard.count)
        throw at(4, 11, "not a job count of this shard's plan");
    id.config = QString::fromUtf8(value(4, "config"));
    return id;
}

int runSweepMergeCommand(const QStringList& args) {
    QCommandLineParser p;
    p.setApplicationDescription(
        "Merges the shards of one sweep (sweep --shard I/N) into the file the one-machine sweep "
        "writes, byte for byte.");
    p.addHelpOption();
    p.addOptions({{"out", "The merged CSV (must not exist).", "FILE"}});
    p.addPositionalArgument("SHARD.csv", "Every shard of the plan, in any order.", "SHARD.csv...");
    if (!p.parse(args)) throw BadInput(str(p.errorText()));
    if (p.isSet("help")) {
        printHelp(p, "sweep merge");
        return kExitOk;
    }
    if (!p.isSet("out")) throw BadInput("--out FILE is required");
    const QString out = p.value("out");
    const QStringList files = p.positionalArguments();
    if (files.isEmpty()) throw BadInput("give the shards' CSV files (SHARD.csv...)");
    if (QFile::exists(out))
        throw BadInput(str(out) + ": exists; remove it or choose another --out");

    // Every check comes before anything is written.
    std::vector<ShardIdentity> ids;
    for (const QString& file : files) {
        if (!QFileInfo(file).isFile()) throw BadInput(str(file) + ": no such file");
        ids.push_back(readShardIdentity(file));
        if (QFile::exists(file + ".progress"))
            throw BadInput(str(file) + ": shard " + str(ids.back().shard.text()) +
                           " is unfinished (" + str(QFileInfo(file).fileName()) +
                           ".progress exists): run its sweep command again to finish it");
    }
    const ShardIdentity& first = ids.front();
    for (std::size_t i = 1; i < ids.size(); ++i)
        if (ids[i].fingerprint != first.fingerprint || ids[i].shard.count != first.shard.count ||
            ids[i].planJobs != first.planJobs)
            throw BadInput(str(files[static_cast<int>(i)]) + ": shard " + str(ids[i].shard.text()) +
                           " of a different plan than " + str(files[0]) + " (shard " +
                           str(first.shard.text()) + " of " + str(first.config) + ", " +
                           std::to_string(first.planJobs) + " jobs; this one is of " +
                           str(ids[i].config) + ", " + std::to_string(ids[i].planJobs) + " jobs)");
    const int count = first.shard.count;
    std::map<int, int> fileOfShard;
    for (std::size_t i = 0; i < ids.size(); ++i) {
        const auto [it, fresh] = fileOfShard.emplace(ids[i].shard.index, static_cast<int>(i));
        if (!fresh)
            throw BadInput(str(files[static_cast<int>(i)]) + " and " + str(files[it->second]) +
                           " are both shard " + str(ids[i].shard.text()) +
                           ": give each shard once");
    }
    std::vector<int> missing;
    for (int s = 1; s <= count; ++s)
        if (!fileOfShard.contains(s)) missing.push_back(s);
    if (!missing.empty())
        throw BadInput(std::string(missing.size() == 1 ? "shard " : "shards ") +
                       numberList(missing) + " of " + std::to_string(count) +
                       " missing: give all " + std::to_string(count) + " shards of the plan");

    // The rows, by job; within a job in the order the shard holds them (the order of its legs).
    QByteArray header;
    std::multimap<int, QByteArray> rows;
    for (std::size_t i = 0; i < ids.size(); ++i) {
        const QString& file = files[static_cast<int>(i)];
        const SweepShard shard = ids[i].shard;
        QFile f(file);
        if (!f.open(QIODevice::ReadOnly)) throw BadInput(str(file) + ": cannot read");
        const QList<QByteArray> lines = f.readAll().split('\n');
        if (lines.size() < 2 || !lines.back().isEmpty())
            throw BadInput(str(file) + ":" + std::to_string(lines.size()) +
                           ": the last line is cut off (no newline)");
        if (i == 0) header = lines[0];
        if (lines[0] != header)
            throw BadInput(str(file) + ":1:1: its columns differ from " + str(files[0]) + "'s");
        std::set<int> present;
        for (int n = 1; n + 1 < lines.size(); ++n) {
            const QByteArray& row = lines[n];
            const int comma = row.indexOf(',');
            bool ok = false;
            const int job = comma > 0 ? row.left(comma).toInt(&ok) : -1;
            const std::string where = str(file) + ":" + std::to_string(n + 1) + ":1: ";
            if (!ok || job < 0) throw BadInput(where + "not a sweep row (no job number first)");
            if (job >= ids[i].planJobs || !shard.contains(job))
                throw BadInput(where + "job " + std::to_string(job) + " is not in shard " +
                               str(shard.text()));
            present.insert(job);
            rows.emplace(job, row);
        }
        std::vector<int> absent;
        for (int job = shard.index - 1; job < ids[i].planJobs; job += count)
            if (!present.contains(job)) absent.push_back(job);
        if (!absent.empty())
            throw BadInput(str(file) + ": shard " + str(shard.text()) + " lacks " +
                           std::to_string(absent.size()) + " of its " +
                           std::to_string(shard.jobsOf(ids[i].planJobs)) + " jobs (" +
                           numberList(absent) +
                           "): an incomplete shard; remove it and run its sweep again");
    }

    QByteArray text = header + "\n";
    for (const auto& [job, row] : rows)
        text += row + "\n";
    if (!writeFileAtomically(out, text, false)) throw BadInput(str(out) + ": cannot write");
    std::printf("sweep merge: %d shards, %d jobs, %zu rows into %s\n", count, first.planJobs,
                rows.size(), qPrintable(out));
    return kExitOk;
}

int runSweepSlurmCommand(const QStringList& args) {
    QCommandLineParser p;
    p.setApplicationDescription(
        "Writes a Slurm job array that runs a sweep in N shards, and the script that merges them "
        "(docs/cluster.md).");
    p.addHelpOption();
    p.addOptions({
        {"config", "The sweep's JSON file (docs/sweeps.md).", "FILE"},
        {"shards", "Array tasks, one shard of the plan each.", "N"},
        {"out-dir", "Folder for sweep.sbatch, merge.sh, the shards and the logs.", "DIR"},
        {"partition", "Slurm partition (default: the cluster's default).", "P"},
        {"time", "Time limit of each task, HH:MM:SS or D-HH:MM:SS (default: the partition's).",
         "HH:MM:SS"},
        {"cpus-per-task", "CPUs of each task, its sweep's --jobs (default 1).", "C", "1"},
    });
    parseOrThrow(p, args);
    if (p.isSet("help")) {
        printHelp(p, "sweep slurm");
        return kExitOk;
    }
    for (const char* required : {"config", "shards", "out-dir"})
        if (!p.isSet(required))
            throw BadInput(std::string("--") + required + " is required (sweep slurm --help)");
    const SweepPlan plan = loadSweepPlan(p.value("config"));
    const int planJobs = static_cast<int>(plan.jobs.size());
    const int shards = static_cast<int>(integerOption(p, "shards", 1, 1000000));
    if (shards > planJobs)
        throw BadInput("--shards: " + std::to_string(shards) + " shards, but the plan has only " +
                       std::to_string(planJobs) + " jobs");
    const int cpus = static_cast<int>(integerOption(p, "cpus-per-task", 1, 4096));
    static const QRegularExpression timeForm("^([0-9]+-)?[0-9]+:[0-5][0-9]:[0-5][0-9]$");
    if (p.isSet("time") && !timeForm.match(p.value("time")).hasMatch())
        throw BadInput("--time: '" + str(p.value("time")) + "' is not HH:MM:SS or D-HH:MM:SS");
    static const QRegularExpression partitionForm("^[A-Za-z0-9_.,-]+$");
    if (p.isSet("partition") && !partitionForm.match(p.value("partition")).hasMatch())
        throw BadInput("--partition: '" + str(p.value("partition")) +
                       "' is not a partition name (letters, digits, _ . - and commas)");
    // #SBATCH lines take no quoting: a folder that needs it is refused rather than mangled.
    const QString dir = QDir::cleanPath(QFileInfo(p.value("out-dir")).absoluteFilePath());
    static const QRegularExpression unsafe("[\\s%'\"\\\\$`]");
    if (dir.contains(unsafe))
        throw BadInput("--out-dir: '" + str(dir) +
                       "' holds a space, quote, backslash, $, ` or %, which #SBATCH lines cannot "
                       "carry; choose another folder");
    // Shards already there must be of this plan and partition: a task would take a finished
    // shard of another plan for its own (and skip it).
    const QStringList existing =
        QDir(dir).entryList({"shard-*.csv", "shard-*.csv.shard"}, QDir::Files, QDir::Name);
    for (const QString& name : existing) {
        if (!name.endsWith(".csv")) continue;
        const QString csv = dir + "/" + name;
        const ShardIdentity id = readShardIdentity(csv);
        if (id.fingerprint != plan.fingerprint || id.shard.count != shards)
            throw BadInput(str(csv) + ": shard " + str(id.shard.text()) + " of " + str(id.config) +
                           ", not of this plan in " + std::to_string(shards) +
                           " shards; choose another --out-dir or remove the old shards");
    }
    if (!QDir().mkpath(dir)) throw BadInput(str(dir) + ": cannot create the folder");

    const QString cli = QCoreApplication::applicationFilePath();
    const QString config = QFileInfo(p.value("config")).absoluteFilePath();
    // Maze paths in the config may be relative to the working directory (docs/sweeps.md), and
    // the plan's fingerprint holds them as written: the tasks run where this command ran.
    const QString workDir = QDir::currentPath();
    const QString n = QString::number(shards);
    auto directives = [&](const QString& name) {
        QString d = "#SBATCH --job-name=" + name + "\n";
        if (p.isSet("partition")) d += "#SBATCH --partition=" + p.value("partition") + "\n";
        return d;
    };

    QString sbatch =
        "#!/bin/bash\n"
        "# A Slurm job array written by `coopdyna-cli sweep slurm` (docs/cluster.md): task I runs\n"
        "# shard I/" +
        n + " of the sweep (the plan's jobs j with j mod " + n +
        " = I - 1) into shard-I.csv.\n"
        "# Submitted again, a task that was cut off (time limit, node failure, scancel) resumes\n"
        "# where it stopped and a finished one exits at once; some tasks only:\n"
        "#   sbatch --array=I,J,... " +
        dir + "/sweep.sbatch\n" + "# Sweep: " + config + " (" + QString::number(planJobs) +
        " jobs). When every task has finished: " + dir + "/merge.sh\n" +
        directives("coopdyna-sweep") + "#SBATCH --array=1-" + n +
        "\n"
        "#SBATCH --ntasks=1\n"
        "#SBATCH --cpus-per-task=" +
        QString::number(cpus) + "\n" +
        (p.isSet("time") ? "#SBATCH --time=" + p.value("time") + "\n" : QString()) +
        "#SBATCH --output=" + dir +
        "/slurm-%A_%a.out\n"
        "set -euo pipefail\n"
        "shard=${SLURM_ARRAY_TASK_ID:?not a Slurm array task: submit this file with sbatch}\n"
        "out=" +
        shellQuote(dir) +
        "/shard-$shard.csv\n"
        "if [ -e \"$out\" ] && [ ! -e \"$out.progress\" ]; then\n"
        "  echo \"shard $shard/" +
        n +
        ": $out is complete\"\n"
        "  exit 0\n"
        "fi\n"
        "cd " +
        shellQuote(workDir) + "\nexec " + shellQuote(cli) + " sweep --config " +
        shellQuote(config) + " --shard \"$shard/" + n +
        "\" --jobs \"${SLURM_CPUS_PER_TASK:-1}\" --out \"$out\"\n";

    const QString merged = dir + "/sweep.csv";
    QString merge = "#!/bin/bash\n"
                    "# Written by `coopdyna-cli sweep slurm` (docs/cluster.md): merges the " +
                    n + " shards of " + dir +
                    "/sweep.sbatch into\n"
                    "# sweep.csv, byte for byte the file the one-machine sweep of the config "
                    "writes; refuses (exit 2,\n"
                    "# nothing written) a missing, unfinished, incomplete or foreign shard. Run it "
                    "when the array\n"
                    "# has finished, or submit it behind the array:\n"
                    "#   sbatch --dependency=afterok:ARRAY_JOB_ID " +
                    dir + "/merge.sh\n" + directives("coopdyna-merge") +
                    "#SBATCH --ntasks=1\n"
                    "#SBATCH --cpus-per-task=1\n"
                    "#SBATCH --output=" +
                    dir +
                    "/merge-%j.out\n"
                    "set -euo pipefail\n"
                    "shards=()\n"
                    "for ((i = 1; i <= " +
                    n + "; i++)); do shards+=(" + shellQuote(dir) +
                    "/shard-$i.csv); done\n"
                    "exec " +
                    shellQuote(cli) + " sweep merge --out " + shellQuote(merged) +
                    " \"${shards[@]}\"\n";

    if (!writeFileAtomically(dir + "/sweep.sbatch", sbatch.toUtf8(), true) ||
        !writeFileAtomically(dir + "/merge.sh", merge.toUtf8(), true))
        throw BadInput(str(dir) + ": cannot write sweep.sbatch and merge.sh");
    const int least = planJobs / shards;
    const int most = least + (planJobs % shards ? 1 : 0);
    std::printf(
        "sweep slurm: %d jobs of %s in %d shards (%s jobs each, %d CPU%s per task)\n", planJobs,
        qPrintable(config), shards,
        qPrintable(least == most ? QString::number(least) : QString("%1-%2").arg(least).arg(most)),
        cpus, cpus == 1 ? "" : "s");
    std::printf("wrote %s/sweep.sbatch and %s/merge.sh; submit the array with:\n", qPrintable(dir),
                qPrintable(dir));
    std::printf("sbatch %s/sweep.sbatch\n", qPrintable(dir));
    std::printf("then, when it has finished: %s/merge.sh   (writes %s)\n", qPrintable(dir),
                qPrintable(merged));
    if (shards > 1000)
        std::fprintf(stderr,
                     "sweep slurm: note: %d tasks exceed Slurm's default MaxArraySize "
                     "(1001); ask your site, or use fewer shards with more CPUs each\n",
                     shards);
    return kExitOk;
}

} // namespace coopdyna::cli
