// Sweeps split over a cluster: the shard partition and identity file (`sweep --shard`), `sweep
// merge` (shards back into the one-machine CSV) and `sweep slurm` (a job array). docs/cluster.md.
#pragma once

#include <QByteArray>
#include <QString>
#include <QStringList>

namespace coopdyna::cli {

// Shard `index` of `count` (1-based): the jobs whose 0-based index j has j mod count == index - 1.
struct SweepShard {
    int index = 1;
    int count = 1;
    bool contains(int job) const { return job % count == index - 1; }
    // Jobs of this shard in a plan of `total` jobs.
    int jobsOf(int total) const { return total / count + (total % count >= index ? 1 : 0); }
    QString text() const { return QString("%1/%2").arg(index).arg(count); }
};

// Parses "I/N" (1 <= I <= N); throws BadInput naming `option` and the problem.
SweepShard parseSweepShard(const QString& text, const char* option);

// What a shard's identity file (OUT.shard, beside the shard's CSV) holds: the plan and the shard.
struct ShardIdentity {
    QByteArray fingerprint; // SweepPlan::fingerprint
    SweepShard shard;
    int planJobs = 0; // jobs of the whole plan
    QString config;   // the config's absolute path, for messages only
};

QString shardIdentityPath(const QString& csv);
QByteArray shardIdentityText(const ShardIdentity& id);
// Reads `csv`.shard; throws BadInput (FILE:LINE:COL) if it is missing or malformed.
ShardIdentity readShardIdentity(const QString& csv);

// `sweep merge --out FILE SHARD.csv...` and `sweep slurm ...` (args: the subcommand name first).
int runSweepMergeCommand(const QStringList& args);
int runSweepSlurmCommand(const QStringList& args);

} // namespace coopdyna::cli
