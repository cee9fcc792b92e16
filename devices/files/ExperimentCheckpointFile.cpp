#include "files/ExperimentCheckpointFile.h"

#include "files/TextFileReader.h"

#include <QFile>
#include <QSaveFile>

namespace coopdyna {

void saveExperimentCheckpoint(const QString& path, const ExperimentCheckpoint& c) {
    QSaveFile file(path);
    const std::string text = std::string(kExperimentCheckpointMagic) + "\noptions " + c.options +
                             "\nrun " + std::to_string(c.run) + "\ncsv_rows " +
                             std::to_string(c.csvRows) + "\ncapped_legs " +
                             std::to_string(c.cappedLegs) + "\n" + c.executor;
    if (!file.open(QIODevice::WriteOnly) ||
        file.write(text.data(), static_cast<qint64>(text.size())) < 0 || !file.commit())
        throw std::runtime_error(path.toStdString() + ": cannot write the checkpoint: " +
                                 file.errorString().toStdString());
}

ExperimentCheckpoint loadExperimentCheckpoint(const QString& path) {
    const TextFile file = readTextFile(path);
    if (!file.error.empty()) throw ExperimentCheckpointError(file.error);
    const std::string& t = file.text;
    const std::string name = path.toStdString();
    ExperimentCheckpoint c;
    std::size_t pos = 0;
    const auto line = [&](int number, const std::string& key) {
        const std::size_t end = t.find('\n', pos);
        if (end == std::string::npos)
            throw ExperimentCheckpointError(name + ":" + std::to_string(number) +
                                            ":1: the checkpoint ends early");
        const std::string l = t.substr(pos, end - pos);
        pos = end + 1;
        if (key.empty()) return l;
        if (l.rfind(key + " ", 0) != 0)
            throw ExperimentCheckpointError(name + ":" + std::to_string(number) + ":1: expected '" +
                                            key + " ...'");
        return l.substr(key.size() + 1);
    };
    const std::string magic = line(1, "");
    if (magic == "coopdyna experiment checkpoint 1")
        throw ExperimentCheckpointError(
            name +
            ":1:32: format 1, written by an older coopdyna, holds neither the deadlock rule's "
            "state nor the prioritized planner's queue, so the run cannot go on exactly as it "
            "would have; this coopdyna reads format 2: start the run again");
    if (magic != kExperimentCheckpointMagic)
        throw ExperimentCheckpointError(name + ":1:1: not an experiment checkpoint ('" +
                                        kExperimentCheckpointMagic + "')");
    c.options = line(2, "options");
    const auto number = [&](int lineNo, const std::string& key, long lo, long hi) {
        const std::string v = line(lineNo, key);
        std::size_t used = 0;
        long x = -1;
        try {
            x = std::stol(v, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != v.size() || v.empty() || x < lo || x > hi)
            throw ExperimentCheckpointError(
                name + ":" + std::to_string(lineNo) + ":" + std::to_string(key.size() + 2) + ": " +
                key + " must be a whole number " + std::to_string(lo) + ".." + std::to_string(hi));
        return x;
    };
    c.run = static_cast<int>(number(3, "run", 1, 1000000));
    c.csvRows = number(4, "csv_rows", 0, 1L << 40);
    c.cappedLegs = number(5, "capped_legs", 0, 1L << 40);
    c.executor = t.substr(pos);
    return c;
}

LegsCsvPrefix readLegsCsvPrefix(const QString& path, long rows) {
    QFile file(path);
    const std::string name = path.toStdString();
    if (!file.open(QIODevice::ReadOnly))
        throw ExperimentCheckpointError(
            name + ": cannot open to resume: " + file.errorString().toStdString());
    if (file.size() > kMaxInputFileBytes * 64)
        throw ExperimentCheckpointError(name + ": too large to resume (" +
                                        std::to_string(file.size()) + " bytes)");
    const QByteArray text = file.readAll();
    LegsCsvPrefix out;
    qsizetype pos = text.indexOf('\n'); // the header
    if (pos < 0)
        throw ExperimentCheckpointError(name +
                                        ":1:1: no header; it is not the CSV of this checkpoint");
    ++pos;
    for (long r = 0; r < rows; ++r) {
        const qsizetype end = text.indexOf('\n', pos);
        if (end < 0)
            throw ExperimentCheckpointError(name + ": has " + std::to_string(r) +
                                            " complete rows, the checkpoint counts " +
                                            std::to_string(rows));
        const QList<QByteArray> f = text.mid(pos, end - pos).split(',');
        LegRecord leg;
        bool ok = f.size() == 7;
        if (ok) {
            bool a = false, b = false, c = false, d = false, e = false, g = false;
            leg.run = f[0].toInt(&a);
            leg.robot = f[1].toInt(&b);
            leg.trial = f[2].toInt(&c);
            leg.leg = f[3] == "back" ? Leg::Back : Leg::Forward;
            leg.steps = f[4].toInt(&d);
            leg.deadlocks = f[5].toInt(&e);
            leg.forced = f[6].toInt(&g);
            ok = a && b && c && d && e && g && (f[3] == "back" || f[3] == "forward");
        }
        if (!ok)
            throw ExperimentCheckpointError(name + ":" + std::to_string(r + 2) +
                                            ":1: not a row of this CSV");
        out.legs.push_back(leg);
        pos = end + 1;
    }
    out.bytes = pos;
    return out;
}

void cutLegsCsv(const QString& path, qint64 bytes) {
    QFile file(path);
    if (!file.resize(bytes))
        throw ExperimentCheckpointError(path.toStdString() +
                                        ": cannot truncate: " + file.errorString().toStdString());
}

std::vector<LegRecord> keepLegsCsvRows(const QString& path, long rows) {
    LegsCsvPrefix prefix = readLegsCsvPrefix(path, rows);
    cutLegsCsv(path, prefix.bytes);
    return std::move(prefix.legs);
}

} // namespace coopdyna
