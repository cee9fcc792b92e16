// The lines of a session's events.log (docs/gui.md, "Recording"): a stable event key and
// key=value fields that a program reads, then the operator's text, e.g.
// `2026-12-18T10:42:03.123Z paused cause=link-lost decision=12 | rig paused: radio link lost`.
// The GUI's recorder writes them, coopdyna-cli run logs the same keys, tests parse them here.
#pragma once

#include "files/RunCause.h"

#include <QDateTime>
#include <QString>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

namespace coopdyna {

enum class SessionEventType {
    Started,        // a run began: run, mode, robots, seed
    Rig,            // what the run runs on (the rig's description)
    Paused,         // cause: operator-pause, or the rig's fault that holds the robots
    Resumed,        // cause: what had held the run (operator-pause, or the rig's fault)
    Stopped,        // cause: operator-stop, hardware-pause, estop, setup
    Finished,       // every robot has done its trials (or had, when a session is resumed)
    SessionResumed, // a recorded run goes on from its checkpoint: run, tick or decision, rows
    Fault,          // a device reports a fault (cause camera-gone or link-lost) in its own words
    Cleared,        // the device's fault is resolved (cause)
    MazeChanged,    // the operator's edit of the world took effect: its cells (MazeChangeEvent.h)
    PlacementAccepted, // the agents go on from where the camera sees the robots (decision, moved)
};

inline constexpr SessionEventType kAllSessionEventTypes[] = {
    SessionEventType::Started,          SessionEventType::Rig,
    SessionEventType::Paused,           SessionEventType::Resumed,
    SessionEventType::Stopped,          SessionEventType::Finished,
    SessionEventType::SessionResumed,   SessionEventType::Fault,
    SessionEventType::Cleared,          SessionEventType::MazeChanged,
    SessionEventType::PlacementAccepted};

// "started", "rig", "paused", "resumed", "stopped", "finished", "session-resumed", "fault",
// "cleared", "maze-changed", "placement-accepted": stable, never translated.
const char* sessionEventKey(SessionEventType type);
std::optional<SessionEventType> sessionEventFromKey(std::string_view key);

struct SessionEvent {
    SessionEventType type = SessionEventType::Started;
    std::optional<RunCause> cause;                   // written first, as `cause=<runCauseKey>`
    std::vector<std::pair<QString, QString>> fields; // then these, in order: run=2, tick=40
    QString text;                                    // for the operator: "paused at tick 40"

    // A field; the value is one word (a space or '|' in it is written as '_').
    SessionEvent& with(const QString& key, const QString& value);
    SessionEvent& with(const QString& key, long long value);
    // The value of `key`, empty when the line has none.
    QString field(const QString& key) const;
};

SessionEvent sessionEvent(SessionEventType type, std::optional<RunCause> cause, QString text);

// A change of the rig's pause as an event: `now` holds the robots -> "paused cause=<now>"; nothing
// holds them any more (nullopt) -> "resumed cause=<what held them>". `held` is what held them
// before and is set to `now`. The same for the window and coopdyna-cli run.
SessionEvent pauseChangeEvent(std::optional<RunCause> now, std::optional<RunCause>& held,
                              QString text);

// "paused cause=link-lost decision=12 | rig paused: radio link lost" (no time, no newline).
QString formatSessionEvent(const SessionEvent& event);

struct SessionEventLine {
    QDateTime time; // UTC
    SessionEvent event;
};

// The event of formatSessionEvent's text (no time); nullopt and `error` for anything else.
std::optional<SessionEvent> parseSessionEvent(const QString& text, QString* error = nullptr);
// One line of events.log: "<UTC ISO 8601 time with ms> " + formatSessionEvent.
std::optional<SessionEventLine> parseSessionEventLine(const QString& line,
                                                      QString* error = nullptr);
// Every line of an events.log; throws std::runtime_error "FILE:LINE: <problem>" at the first
// line that is not an event. A torn last line (the recorder writes whole lines, so only a kill
// leaves one) is refused too, or left unread with TornTail::Skip (a resume after a kill).
enum class TornTail { Refuse, Skip };
std::vector<SessionEventLine> loadSessionEvents(const QString& path,
                                                TornTail torn = TornTail::Refuse);

} // namespace coopdyna
