#include "files/MazeChangeEvent.h"

#include <QStringList>

namespace coopdyna {

const char* mazeChangeTimingKey(MazeChangeTiming timing) {
    return timing == MazeChangeTiming::NextDecision ? "next-decision" : "between-trials";
}

std::optional<MazeChangeTiming> mazeChangeTimingFromKey(const QString& key) {
    for (MazeChangeTiming t : {MazeChangeTiming::NextDecision, MazeChangeTiming::BetweenTrials})
        if (key == QLatin1String(mazeChangeTimingKey(t))) return t;
    return std::nullopt;
}

namespace {

QString cellList(const std::vector<Cell>& cells) {
    QStringList parts;
    for (Cell c : cells)
        parts << QString::fromStdString(cellText(c));
    if (parts.size() <= 1) return parts.join(QString());
    const QString last = parts.takeLast();
    return parts.join(QStringLiteral(", ")) + QStringLiteral(" and ") + last;
}

} // namespace

QString mazeChangeText(const MazeChange& change) {
    QStringList parts;
    if (!change.blocked.empty()) parts << cellList(change.blocked) + QStringLiteral(" blocked");
    if (!change.freed.empty()) parts << cellList(change.freed) + QStringLiteral(" freed");
    if (change.goal)
        parts << QStringLiteral("the goal moved to ") +
                     QString::fromStdString(cellText(*change.goal));
    return parts.isEmpty() ? QStringLiteral("nothing changed") : parts.join(QStringLiteral(", "));
}

SessionEvent mazeChangedEvent(const MazeChange& change, MazeChangeTiming timing,
                              const QString& atKey, long at) {
    SessionEvent e = sessionEvent(SessionEventType::MazeChanged, std::nullopt,
                                  QStringLiteral("maze changed after %1 %2: %3")
                                      .arg(atKey)
                                      .arg(at)
                                      .arg(mazeChangeText(change)));
    e.with(atKey, at)
        .with(QStringLiteral("when"), QString::fromLatin1(mazeChangeTimingKey(timing)))
        .with(QStringLiteral("blocked"), QString::fromStdString(cellsWord(change.blocked)))
        .with(QStringLiteral("freed"), QString::fromStdString(cellsWord(change.freed)))
        .with(QStringLiteral("goal"),
              change.goal ? QString::fromStdString(cellsWord({*change.goal})) : QString());
    return e;
}

std::optional<RecordedMazeChange> recordedMazeChange(const SessionEvent& event,
                                                     const QString& atKey, QString* error) {
    const auto fail = [&](const QString& what) -> std::optional<RecordedMazeChange> {
        if (error) *error = what;
        return std::nullopt;
    };
    if (event.type != SessionEventType::MazeChanged)
        return fail(QStringLiteral("not maze-changed"));
    RecordedMazeChange recorded;
    bool ok = false;
    recorded.at = event.field(atKey).toLong(&ok);
    if (!ok || recorded.at < 0)
        return fail(QStringLiteral("maze-changed without a %1= count").arg(atKey));
    for (const char* key : {"blocked", "freed", "goal"}) {
        const QString word = event.field(QLatin1String(key));
        const std::optional<std::vector<Cell>> cells = cellsFromWord(word.toStdString());
        if (word.isEmpty() || !cells)
            return fail(QStringLiteral("maze-changed %1=%2 is not a list of row,column cells")
                            .arg(QLatin1String(key), word));
        if (key == std::string_view("blocked")) recorded.change.blocked = *cells;
        if (key == std::string_view("freed")) recorded.change.freed = *cells;
        if (key == std::string_view("goal")) {
            if (cells->size() > 1)
                return fail(QStringLiteral("maze-changed goal=%1 names more "
                                           "than one cell")
                                .arg(word));
            if (!cells->empty()) recorded.change.goal = cells->front();
        }
    }
    return recorded;
}

} // namespace coopdyna
