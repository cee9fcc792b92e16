// Which cause a banner line belongs to: a run's (files/RunCause.h) or the window's own (a file it
// could not read or write, settings it adjusted, an action it refused). One line per key; no key
// is a free string.
#pragma once

#include "files/RunCause.h"

#include <QString>
#include <variant>

namespace coopdyna {

enum class WindowCause {
    RobotsConfig,    // --robots-config could not be read
    RigMarkers,      // more robots than the rig has markers for
    Settings,        // restored settings that no longer fit were adjusted
    MazeFile,        // a maze file could not be opened (a second bad one replaces the first)
    MazeSave,        // the maze could not be saved
    Export,          // the learning curves could not be exported
    CalibrationFile, // a calibration file could not be loaded
    CalibrationSave, // a calibration could not be saved
    LearnedKept,     // a maze edit hid the last run's learned state: kept, Undo shows it again
    RunSummary,      // what the run that just ended did (until the next run starts)
    // Refusals: an action the run's state does not allow, with the reason; they are about the
    // state they were made in and go when it changes.
    RefusedEdit,
    RefusedOpen,
    RefusedPause,
    RefusedStop,
    RefusedCalibrate,
    RefusedStart, // Start while a latched E-STOP holds the run (release it, or Stop)
};

inline constexpr WindowCause kAllWindowCauses[] = {
    WindowCause::RobotsConfig,     WindowCause::RigMarkers,      WindowCause::Settings,
    WindowCause::MazeFile,         WindowCause::MazeSave,        WindowCause::Export,
    WindowCause::CalibrationFile,  WindowCause::CalibrationSave, WindowCause::RefusedEdit,
    WindowCause::RefusedOpen,      WindowCause::RefusedPause,    WindowCause::RefusedStop,
    WindowCause::RefusedCalibrate, WindowCause::LearnedKept,     WindowCause::RunSummary,
    WindowCause::RefusedStart};

bool isRefusal(WindowCause cause);
// For the log: "maze-file", "refused-stop" (stable, like runCauseKey's).
const char* windowCauseKey(WindowCause cause);

using NoticeKey = std::variant<RunCause, WindowCause>;

// runCauseKey or windowCauseKey: the key's name in the window's log lines.
QString noticeKeyName(const NoticeKey& key);
bool isRefusal(const NoticeKey& key);

} // namespace coopdyna
