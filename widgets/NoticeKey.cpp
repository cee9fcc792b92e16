#include "NoticeKey.h"

namespace coopdyna {

bool isRefusal(WindowCause cause) {
    switch (cause) {
    case WindowCause::RefusedEdit:
    case WindowCause::RefusedOpen:
    case WindowCause::RefusedPause:
    case WindowCause::RefusedStop:
    case WindowCause::RefusedCalibrate:
    case WindowCause::RefusedStart:
        return true;
    default:
        return false;
    }
}

const char* windowCauseKey(WindowCause cause) {
    switch (cause) {
    case WindowCause::RobotsConfig:
        return "robots-config";
    case WindowCause::RigMarkers:
        return "rig-markers";
    case WindowCause::Settings:
        return "settings";
    case WindowCause::MazeFile:
        return "maze-file";
    case WindowCause::MazeSave:
        return "maze-save";
    case WindowCause::Export:
        return "export";
    case WindowCause::CalibrationFile:
        return "calibration-file";
    case WindowCause::CalibrationSave:
        return "calibration-save";
    case WindowCause::LearnedKept:
        return "learned-kept";
    case WindowCause::RunSummary:
        return "run-summary";
    case WindowCause::RefusedEdit:
        return "refused-edit";
    case WindowCause::RefusedOpen:
        return "refused-open";
    case WindowCause::RefusedPause:
        return "refused-pause";
    case WindowCause::RefusedStop:
        return "refused-stop";
    case WindowCause::RefusedCalibrate:
        return "refused-calibrate";
    case WindowCause::RefusedStart:
        return "refused-start";
    }
    return "?";
}

QString noticeKeyName(const NoticeKey& key) {
    if (const RunCause* run = std::get_if<RunCause>(&key))
        return QString::fromLatin1(runCauseKey(*run));
    return QString::fromLatin1(windowCauseKey(std::get<WindowCause>(key)));
}

bool isRefusal(const NoticeKey& key) {
    const WindowCause* window = std::get_if<WindowCause>(&key);
    return window && isRefusal(*window);
}

} // namespace coopdyna
