// Why a run is paused, stopped or held: one typed cause with its reason, shared by the grid
// executor, the simulated rig and the hardware rig; the state label and the banner are written
// from it (and nowhere else).
#pragma once

#include <QMetaType>
#include <QString>
#include <optional>
#include <string>
#include <vector>

namespace coopdyna {

enum class EngineState; // TeamSnapshot.h

enum class RunCause {
    OperatorPause, // Pause (F6): the run waits, Start resumes it
    OperatorStop,  // Stop (F8)
    HardwarePause, // Pause on the hardware rig stops the run (a real robot cannot be frozen)
    EmergencyStop, // E-STOP (Esc, button, menu)
    Finished,      // every robot has done its trials
    // Faults of the rig: the robots are stopped and the trial waits until each clears.
    LinkLost,     // the radio link is down
    CameraGone,   // no frames from the camera
    TrackingLost, // a robot is not seen by the tracker
    Placement,    // a robot must be put back where its agent believes it is
    // Reports of the engines (the grid's and the rig session): the run did not start or resume,
    // or goes on without its recording.
    Setup,     // the maze, the settings or the rig refuse to start
    Resume,    // a recorded session cannot be resumed
    Recording, // the session's files cannot be written (the run goes on)
};

// An active cause and what the operator needs to know about it ("robot 2", the placement lines,
// the camera's error): empty when the cause says it all.
struct RunCauseNotice {
    RunCause cause;
    std::string detail;
    bool operator==(const RunCauseNotice&) const = default;
};

// A fault holds the robots while it lasts; the others end or pause the run by a decision.
bool isRigFault(RunCause cause);
// The banner's key of the cause (one banner line per key; the engines report each cause once).
QString runCauseKey(RunCause cause);
// Short, for the state label: "radio link lost".
QString runCauseTitle(RunCause cause);
// The banner line: what happened, what the robots do, what clears it.
QString runCauseMessage(const RunCauseNotice& notice);

// The state label: text, a style sheet and a tooltip. `stopCause` says why a stopped run stopped
// (the operator's Stop or the hardware rig's Pause); `faults` are the rig's active faults.
struct RunStateText {
    QString text;
    QString style;
    QString tip;
};
RunStateText runStateText(EngineState state, std::optional<RunCause> stopCause,
                          const std::vector<RunCauseNotice>& faults);

} // namespace coopdyna

Q_DECLARE_METATYPE(coopdyna::RunCause)
