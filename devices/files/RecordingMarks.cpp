#include "files/RecordingMarks.h"

#include "files/LegsCsv.h"
#include "files/SessionEventLog.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <algorithm>
#include <charconv>
#include <map>
#include <string_view>

namespace coopdyna {

namespace {

std::string_view field(std::string_view text, int n) { // the n-th space-separated word, 0-based
    std::size_t a = 0;
    for (int i = 0; i < n; ++i) {
        a = text.find(' ', a);
        if (a == std::string_view::npos) return {};
        ++a;
    }
    const std::size_t b = std::min(text.find(' ', a), text.size());
    return text.substr(a, b - a);
}

template <typename T> std::optional<T> number(std::string_view s) {
    T v{};
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
    return v;
}

std::optional<long> longField(const SessionEvent& e, const char* key) {
    bool ok = false;
    const long v = e.field(QString::fromLatin1(key)).toLong(&ok);
    return ok ? std::optional(v) : std::nullopt;
}

std::vector<LegRecord> runLegs(const QString& directory, int run, QStringList& notices) {
    std::vector<LegRecord> legs;
    QFile file(QDir(directory).filePath(QStringLiteral("legs.csv")));
    if (!file.open(QIODevice::ReadOnly | QIODevice::Text)) {
        notices << QStringLiteral("%1: cannot read it: no learning curves").arg(file.fileName());
        return legs;
    }
    file.readLine(); // the header
    while (!file.atEnd()) {
        const QByteArray line = file.readLine();
        if (!line.endsWith('\n')) break; // a torn last line
        const std::optional<LegRecord> leg =
            parseLegsCsvRow(std::string_view(line.constData(), line.size() - 1));
        if (leg && leg->run == run) legs.push_back(*leg);
    }
    return legs;
}

QString legText(const LegRecord& leg) {
    return QStringLiteral("robot %1: its %2 leg of trial %3 ended after %4 steps, %5 deadlock(s)")
        .arg(leg.robot)
        .arg(leg.leg == Leg::Forward ? QStringLiteral("forward") : QStringLiteral("back"))
        .arg(leg.trial)
        .arg(leg.steps)
        .arg(leg.deadlocks);
}

// The events.log marks of `runIndex` (the `occurrence`-th run record of its run number).
void addEventMarks(RunTimeline& t, const Recording& rec, const replay::RunIndex& runIndex,
                   int occurrence) {
    const QString path = QDir(rec.directory).filePath(QStringLiteral("events.log"));
    if (!QFileInfo::exists(path)) {
        t.notices
            << QStringLiteral("%1 is missing: no pauses, faults or E-STOPs are marked").arg(path);
        return;
    }
    std::vector<SessionEventLine> events;
    try {
        events = loadSessionEvents(path, TornTail::Skip);
    } catch (const std::exception& e) {
        t.notices << QStringLiteral("%1: no pauses, faults or E-STOPs are marked")
                         .arg(QString::fromStdString(e.what()));
        return;
    }
    // The run's part: from its `occurrence`-th start (`started` or `session-resumed` of its run
    // number) to the next start of any run.
    const auto isStart = [](const SessionEvent& e) {
        return e.type == SessionEventType::Started || e.type == SessionEventType::SessionResumed;
    };
    std::size_t begin = events.size();
    int seen = 0;
    for (std::size_t i = 0; i < events.size(); ++i)
        if (isStart(events[i].event) && longField(events[i].event, "run") == runIndex.run &&
            seen++ == occurrence) {
            begin = i;
            break;
        }
    if (begin == events.size()) {
        t.notices << QStringLiteral("%1 has no start of this run: no pauses, faults or E-STOPs "
                                    "are marked")
                         .arg(path);
        return;
    }
    const QDateTime start = events[begin].time;
    std::map<long, QString> mazeTexts; // maze-changed by tick: the cells, for the `m` marks
    for (std::size_t i = begin + 1; i < events.size() && !isStart(events[i].event); ++i) {
        const SessionEvent& e = events[i].event;
        std::optional<long> tick = longField(e, "tick");
        if (!tick) tick = longField(e, "decision");
        std::optional<double> seconds;
        bool ok = false;
        if (const double s = e.field(QStringLiteral("t")).toDouble(&ok); ok) seconds = s;
        if (!seconds) seconds = static_cast<double>(start.msecsTo(events[i].time)) / 1000.0;
        const bool estop = e.cause == RunCause::EmergencyStop;
        const QString cause =
            e.cause ? QStringLiteral(" (cause %1)").arg(QString::fromLatin1(runCauseKey(*e.cause)))
                    : QString();
        RecordingMark m;
        m.decision = decisionOfEvent(t, tick, seconds);
        switch (e.type) {
        case SessionEventType::Paused:
        case SessionEventType::Resumed:
            m.kind = estop ? RecordingMarkKind::EmergencyStop : RecordingMarkKind::Pause;
            break;
        case SessionEventType::Stopped:
            m.kind = estop ? RecordingMarkKind::EmergencyStop : RecordingMarkKind::Stop;
            break;
        case SessionEventType::Fault:
        case SessionEventType::Cleared:
            m.kind = RecordingMarkKind::Fault;
            break;
        case SessionEventType::PlacementAccepted:
            m.kind = RecordingMarkKind::Placement;
            break;
        case SessionEventType::MazeChanged:
            if (tick) mazeTexts[*tick] = e.text;
            continue;
        default:
            continue;
        }
        m.text = QStringLiteral("%1%2").arg(e.text, cause);
        t.marks.push_back(std::move(m));
    }
    for (RecordingMark& m : t.marks) {
        if (m.kind != RecordingMarkKind::MazeChange || m.decision < 1) continue;
        const auto it = mazeTexts.find(t.ticks[static_cast<std::size_t>(m.decision - 1)]);
        if (it != mazeTexts.end()) m.text += QStringLiteral(": ") + it->second;
    }
}

} // namespace

long decisionOfEvent(const RunTimeline& t, std::optional<long> tick,
                     std::optional<double> seconds) {
    if (tick)
        return static_cast<long>(std::upper_bound(t.ticks.begin(), t.ticks.end(), *tick) -
                                 t.ticks.begin());
    if (seconds)
        return static_cast<long>(std::upper_bound(t.seconds.begin(), t.seconds.end(), *seconds) -
                                 t.seconds.begin());
    return 0;
}

RunTimeline runTimeline(const Recording& rec, std::size_t run) {
    RunTimeline t;
    const RecordedRun& rr = rec.runs[run];
    const replay::RunIndex& ri = rec.index.runs[rr.indexRun];
    int occurrence = 0;
    for (std::size_t i = 0; i < rr.indexRun; ++i)
        if (rec.index.runs[i].run == ri.run) ++occurrence;
    t.legs = runLegs(rec.directory, rr.run, t.notices);
    // A leg end's details are the robot's next row of legs.csv, while the recording and the file
    // count the same legs: not after a resume (the recording holds the decisions the crash lost
    // once more, legs.csv only once).
    bool resumed = occurrence > 0;
    std::map<int, std::vector<const LegRecord*>> rowsOf;
    for (const LegRecord& leg : t.legs)
        rowsOf[leg.robot].push_back(&leg);
    std::map<int, std::size_t> ended;
    int leading = 0;
    long k = 0;
    for (std::size_t e = ri.first; e < ri.end; ++e) {
        const replay::RecordEntry& entry = rec.index.entries[e];
        const std::string_view text = entry.text;
        switch (entry.kind) {
        case 't':
            leading = static_cast<int>(entry.tick);
            break;
        case 'r':
            resumed = true;
            break;
        case 'd': {
            ++k;
            // The leading trial falls back when the robot ahead has finished: a trial begins
            // once, when the first robot reaches it.
            if (t.trials.empty() || t.trials.back().first < leading) {
                t.trials.emplace_back(leading, k);
                t.marks.push_back({k, RecordingMarkKind::Trial, 0,
                                   QStringLiteral("trial %1 begins").arg(leading)});
            }
            t.ticks.push_back(entry.tick);
            t.seconds.push_back(number<double>(field(text, 2)).value_or(0.0));
            QStringList deadlocked;
            for (int w = 3;; ++w) { // "R:CELL:A:O[f][k][g]"
                const std::string_view move = field(text, w);
                if (move.empty()) break;
                const std::string_view flags = move.substr(move.rfind(':') + 1);
                if (flags.find('k') != std::string_view::npos)
                    deadlocked << QString::fromLatin1(move.substr(0, move.find(':')));
            }
            if (!deadlocked.isEmpty())
                t.marks.push_back({k, RecordingMarkKind::Deadlock, 0,
                                   QStringLiteral("deadlock: robots %1 (decision %2)")
                                       .arg(deadlocked.join(QStringLiteral(", ")))
                                       .arg(entry.tick)});
            break;
        }
        case 'l': {
            if (field(text, 2) != "e") break;
            const int robot = number<int>(field(text, 1)).value_or(0);
            RecordingMark m{k, RecordingMarkKind::LegEnd, robot,
                            QStringLiteral("robot %1: its leg ended").arg(robot)};
            const std::vector<const LegRecord*>& rows = rowsOf[robot];
            const std::size_t n = ended[robot]++;
            if (!resumed && n < rows.size()) m.text = legText(*rows[n]);
            t.marks.push_back(std::move(m));
            break;
        }
        case 'm':
            t.marks.push_back(
                {k, RecordingMarkKind::MazeChange, 0,
                 k > 0 ? QStringLiteral("the maze changed after decision %1").arg(t.ticks.back())
                       : QStringLiteral("the maze changed before the first "
                                        "decision")});
            break;
        default:
            break;
        }
    }
    addEventMarks(t, rec, ri, occurrence);
    std::stable_sort(
        t.marks.begin(), t.marks.end(),
        [](const RecordingMark& a, const RecordingMark& b) { return a.decision < b.decision; });
    return t;
}

} // namespace coopdyna
