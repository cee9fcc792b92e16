#include "files/SessionEventLog.h"

#include <QFile>
#include <QStringList>
#include <stdexcept>

namespace coopdyna {

const char* sessionEventKey(SessionEventType type) {
    switch (type) {
    case SessionEventType::Started:
        return "started";
    case SessionEventType::Rig:
        return "rig";
    case SessionEventType::Paused:
        return "paused";
    case SessionEventType::Resumed:
        return "resumed";
    case SessionEventType::Stopped:
        return "stopped";
    case SessionEventType::Finished:
        return "finished";
    case SessionEventType::SessionResumed:
        return "session-resumed";
    case SessionEventType::Fault:
        return "fault";
    case SessionEventType::Cleared:
        return "cleared";
    case SessionEventType::MazeChanged:
        return "maze-changed";
    case SessionEventType::PlacementAccepted:
        return "placement-accepted";
    }
    return "?";
}

std::optional<SessionEventType> sessionEventFromKey(std::string_view key) {
    for (const SessionEventType t : kAllSessionEventTypes)
        if (key == sessionEventKey(t)) return t;
    return std::nullopt;
}

SessionEvent& SessionEvent::with(const QString& key, const QString& value) {
    QString word = value;
    for (QChar& c : word)
        if (c.isSpace() || c == '|') c = '_';
    fields.emplace_back(key, word.isEmpty() ? QStringLiteral("_") : word);
    return *this;
}

SessionEvent& SessionEvent::with(const QString& key, long long value) {
    return with(key, QString::number(value));
}

QString SessionEvent::field(const QString& key) const {
    for (const auto& [k, v] : fields)
        if (k == key) return v;
    return {};
}

SessionEvent sessionEvent(SessionEventType type, std::optional<RunCause> cause, QString text) {
    SessionEvent e;
    e.type = type;
    e.cause = cause;
    e.text = std::move(text);
    return e;
}

SessionEvent pauseChangeEvent(std::optional<RunCause> now, std::optional<RunCause>& held,
                              QString text) {
    const std::optional<RunCause> before = held;
    held = now;
    return now ? sessionEvent(SessionEventType::Paused, now, std::move(text))
               : sessionEvent(SessionEventType::Resumed, before, std::move(text));
}

QString formatSessionEvent(const SessionEvent& event) {
    QString line = QString::fromLatin1(sessionEventKey(event.type));
    if (event.cause)
        line += QStringLiteral(" cause=") + QString::fromLatin1(runCauseKey(*event.cause));
    for (const auto& [key, value] : event.fields)
        line += ' ' + key + '=' + value;
    QString text = event.text;
    text.replace('\n', ' ');
    return line + QStringLiteral(" | ") + text;
}

std::optional<SessionEvent> parseSessionEvent(const QString& text, QString* error) {
    const auto fail = [error](const QString& why) -> std::optional<SessionEvent> {
        if (error) *error = why;
        return std::nullopt;
    };
    const qsizetype bar = text.indexOf(QStringLiteral(" | "));
    if (bar < 0) return fail(QStringLiteral("no ' | ' before the operator's text"));
    const QStringList words = text.left(bar).split(' ');
    SessionEvent event;
    const std::optional<SessionEventType> type = sessionEventFromKey(words.front().toStdString());
    if (!type) return fail(QStringLiteral("'%1' is not an event").arg(words.front()));
    event.type = *type;
    for (qsizetype i = 1; i < words.size(); ++i) {
        const qsizetype eq = words[i].indexOf('=');
        if (eq <= 0 || eq == words[i].size() - 1)
            return fail(QStringLiteral("'%1' is not key=value").arg(words[i]));
        const QString key = words[i].left(eq), value = words[i].mid(eq + 1);
        if (key == QLatin1String("cause") && i == 1) {
            event.cause = runCauseFromKey(value.toStdString());
            if (!event.cause) return fail(QStringLiteral("'%1' is not a cause").arg(value));
        } else {
            event.fields.emplace_back(key, value);
        }
    }
    event.text = text.mid(bar + 3);
    return event;
}

std::optional<SessionEventLine> parseSessionEventLine(const QString& line, QString* error) {
    const qsizetype space = line.indexOf(' ');
    SessionEventLine parsed;
    parsed.time = QDateTime::fromString(line.left(space), Qt::ISODateWithMs);
    if (space < 0 || !parsed.time.isValid() || parsed.time.timeSpec() != Qt::UTC) {
        if (error) *error = QStringLiteral("no UTC time at the start of the line");
        return std::nullopt;
    }
    std::optional<SessionEvent> event = parseSessionEvent(line.mid(space + 1), error);
    if (!event) return std::nullopt;
    parsed.event = std::move(*event);
    return parsed;
}

std::vector<SessionEventLine> loadSessionEvents(const QString& path, TornTail torn) {
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly))
        throw std::runtime_error(path.toStdString() +
                                 ": cannot read: " + file.errorString().toStdString());
    const QByteArray bytes = file.readAll();
    const QList<QByteArray> raw = bytes.split('\n');
    std::vector<SessionEventLine> lines;
    for (qsizetype i = 0; i + 1 < raw.size(); ++i) { // the last piece follows the last newline
        QString error;
        std::optional<SessionEventLine> line =
            parseSessionEventLine(QString::fromUtf8(raw[i]), &error);
        if (!line)
            throw std::runtime_error(path.toStdString() + ':' + std::to_string(i + 1) + ": " +
                                     error.toStdString());
        lines.push_back(std::move(*line));
    }
    if (!raw.back().isEmpty() && torn == TornTail::Refuse)
        throw std::runtime_error(path.toStdString() + ':' + std::to_string(raw.size()) +
                                 ": a torn line (no newline at its end)");
    return lines;
}

} // namespace coopdyna
