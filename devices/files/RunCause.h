// Why a run is paused, stopped or held, as one type with a stable key per value: the window's
// state label and banner (widgets/RunCause.h writes their text), the session's events.log and
// coopdyna-cli run's log all name a cause by it.
#pragma once

#include <optional>
#include <string_view>

namespace coopdyna {

enum class RunCause {
    OperatorPause, // Pause (F6): the run waits, Start resumes it
    OperatorStop,  // Stop (F8)
    HardwarePause, // Pause stopped the run on a rig that cannot pause (before issue 27: hardware)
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

inline constexpr RunCause kAllRunCauses[] = {
    RunCause::OperatorPause, RunCause::OperatorStop, RunCause::HardwarePause,
    RunCause::EmergencyStop, RunCause::Finished,     RunCause::LinkLost,
    RunCause::CameraGone,    RunCause::TrackingLost, RunCause::Placement,
    RunCause::Setup,         RunCause::Resume,       RunCause::Recording};

// A fault holds the robots while it lasts; the others end or pause the run by a decision.
bool isRigFault(RunCause cause);
// The stable, machine-readable key ("link-lost", "operator-pause", "estop"): events.log's
// `cause=` field, the CLI's log, the window's log lines. Never translated, never changed.
const char* runCauseKey(RunCause cause);
// The cause of a key, nullopt for anything else.
std::optional<RunCause> runCauseFromKey(std::string_view key);

} // namespace coopdyna
