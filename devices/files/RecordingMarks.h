// What a replay's timeline marks, read from a session's files (docs/recording.md, "The replay
// window"): each decision's recorded time, the trials, leg ends, deadlocks and maze changes of
// recording.log, and the pauses, faults and E-STOPs of events.log placed at the decision they
// followed; and the run's rows of legs.csv (the learning curves up to a moment).
#pragma once

#include "experiment/GridExecutor.h"
#include "files/RecordingFile.h"

#include <QString>
#include <QStringList>
#include <utility>
#include <vector>

namespace coopdyna {

enum class RecordingMarkKind {
    Trial,         // the team's leading trial begins (recording.log `t`)
    LegEnd,        // a robot's leg ended (`l R e`)
    Deadlock,      // a paper deadlock among the decision's robots (`k` in a `d` record)
    MazeChange,    // the world was replaced (`m`)
    Pause,         // paused or resumed (events.log, with its cause)
    Stop,          // the run was stopped
    Fault,         // a device's fault, or its clearing
    EmergencyStop, // E-STOP and its release
    Placement,     // the agents went on from where the camera saw the robots
};

struct RecordingMark {
    long decision = 0; // the decision record it follows (0: before the first), 1-based
    RecordingMarkKind kind = RecordingMarkKind::Trial;
    int robot = 0; // LegEnd: the robot (1-based)
    QString text;  // for the operator: what happened
};

// One recorded run (a run record of recording.log) laid out for a timeline.
struct RunTimeline {
    std::vector<double> seconds;              // per decision record ([k - 1]), as recorded
    std::vector<long> ticks;                  // the decision's number (`d TICK`) per record
    std::vector<std::pair<int, long>> trials; // (trial, its first decision record), rising
    std::vector<RecordingMark> marks;         // in decision order
    std::vector<LegRecord> legs;              // legs.csv's rows of this run, in file order
    QStringList notices;                      // what the marks lack (no events.log, ...)
};

// `run`: which of recording.runs. Reads `recording.directory`'s events.log and legs.csv (a missing
// or unreadable one is a notice, not an error).
RunTimeline runTimeline(const Recording& recording, std::size_t run);

// The decision record an events.log event of the run followed: by its `tick=` or `decision=`
// field when it has one, else by its `t=` field (rig seconds, coopdyna-cli run) or its UTC time
// since the run's first event (`started` or `session-resumed`), against the decisions' recorded
// seconds.
long decisionOfEvent(const RunTimeline& timeline, std::optional<long> tick,
                     std::optional<double> seconds);

} // namespace coopdyna
