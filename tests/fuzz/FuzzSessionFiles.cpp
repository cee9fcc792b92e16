// libFuzzer target: a session folder's crash-safety files, read as a resume reads them. The input
// is a checkpoint file, then optionally "\n%%\n" and a legs CSV. Each reader either accepts or
// refuses with an error that names the file; a refusal changes no file; what is accepted
// round-trips.
#include "FuzzRefusal.h"
#include "files/ExperimentCheckpointFile.h"

#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <cstdlib>

using namespace coopdyna;

namespace {

void writeFile(const QString& path, const QByteArray& bytes) {
    QFile f(path);
    if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate) || f.write(bytes) != bytes.size())
        std::abort();
}

QByteArray readFile(const QString& path) {
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) std::abort();
    return f.readAll();
}

bool sameLegs(const std::vector<LegRecord>& a, const std::vector<LegRecord>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i].run != b[i].run || a[i].robot != b[i].robot || a[i].trial != b[i].trial ||
            a[i].leg != b[i].leg || a[i].steps != b[i].steps || a[i].deadlocks != b[i].deadlocks)
            return false;
    return true;
}

// The legs CSV against `rows`: a refusal names the file and leaves it as it was; an acceptance
// keeps exactly `rows` whole rows, and cutting a copy there reads back the same legs.
void checkLegs(const QDir& dir, const QByteArray& legsText, long rows) {
    const QString legs = dir.filePath(QStringLiteral("legs.csv"));
    writeFile(legs, legsText);
    LegsCsvPrefix prefix;
    try {
        prefix = readLegsCsvPrefix(legs, rows);
    } catch (const ExperimentCheckpointError& e) {
        if (!fuzz::namesTheSource(e.what(), legs.toStdString(), legsText)) std::abort();
        if (readFile(legs) != legsText) std::abort();
        return;
    }
    if (static_cast<long>(prefix.legs.size()) != rows) std::abort();
    if (prefix.bytes < 1 || prefix.bytes > legsText.size() || legsText[prefix.bytes - 1] != '\n')
        std::abort();
    if (readFile(legs) != legsText) std::abort(); // reading changes nothing
    const QString copy = dir.filePath(QStringLiteral("legs-copy.csv"));
    writeFile(copy, legsText);
    const std::vector<LegRecord> kept = keepLegsCsvRows(copy, rows);
    if (readFile(copy) != legsText.left(prefix.bytes) || !sameLegs(kept, prefix.legs)) std::abort();
    if (!sameLegs(readLegsCsvPrefix(copy, rows).legs, prefix.legs)) std::abort();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // In memory where there is a tmpfs: the checkpoint writer syncs its file to disk, which on a
    // disk costs milliseconds an input.
    static QTemporaryDir scratch(QDir(QStringLiteral("/dev/shm")).exists()
                                     ? QStringLiteral("/dev/shm/coopdyna-fuzz-XXXXXX")
                                     : QDir::tempPath() + QStringLiteral("/coopdyna-fuzz-XXXXXX"));
    if (!scratch.isValid()) std::abort();
    const QDir dir(scratch.path());
    const QByteArray input(reinterpret_cast<const char*>(data), static_cast<qsizetype>(size));
    const qsizetype split = input.indexOf("\n%%\n");
    const QByteArray checkpointText = split < 0 ? input : input.left(split + 1);
    const QByteArray legsText = split < 0 ? QByteArray() : input.mid(split + 4);

    const QString checkpointPath = dir.filePath(QStringLiteral("checkpoint.txt"));
    writeFile(checkpointPath, checkpointText);
    ExperimentCheckpoint checkpoint;
    try {
        checkpoint = loadExperimentCheckpoint(checkpointPath);
    } catch (const ExperimentCheckpointError& e) {
        if (!fuzz::namesTheSource(e.what(), checkpointPath.toStdString(), checkpointText))
            std::abort();
        if (readFile(checkpointPath) != checkpointText) std::abort();
        return 0;
    }
    // Accepted: saved again, it loads to the same checkpoint.
    const QString again = dir.filePath(QStringLiteral("again.txt"));
    saveExperimentCheckpoint(again, checkpoint);
    const ExperimentCheckpoint back = loadExperimentCheckpoint(again);
    if (back.options != checkpoint.options || back.run != checkpoint.run ||
        back.csvRows != checkpoint.csvRows || back.executor != checkpoint.executor)
        std::abort();
    if (split >= 0) checkLegs(dir, legsText, std::min<long>(checkpoint.csvRows, 10000));
    return 0;
}
