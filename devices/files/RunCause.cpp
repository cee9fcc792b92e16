#include "files/RunCause.h"

namespace coopdyna {

bool isRigFault(RunCause cause) {
    switch (cause) {
    case RunCause::LinkLost:
    case RunCause::CameraGone:
    case RunCause::TrackingLost:
    case RunCause::Placement:
        return true;
    default:
        return false;
    }
}

const char* runCauseKey(RunCause cause) {
    switch (cause) {
    case RunCause::OperatorPause:
        return "operator-pause";
    case RunCause::OperatorStop:
        return "operator-stop";
    case RunCause::HardwarePause:
        return "hardware-pause";
    case RunCause::EmergencyStop:
        return "estop";
    case RunCause::Finished:
        return "finished";
    case RunCause::LinkLost:
        return "link-lost";
    case RunCause::CameraGone:
        return "camera-gone";
    case RunCause::TrackingLost:
        return "tracking-lost";
    case RunCause::Placement:
        return "placement";
    case RunCause::Setup:
        return "setup";
    case RunCause::Resume:
        return "resume";
    case RunCause::Recording:
        return "recording";
    }
    return "?";
}

std::optional<RunCause> runCauseFromKey(std::string_view key) {
    for (const RunCause c : kAllRunCauses)
        if (key == runCauseKey(c)) return c;
    return std::nullopt;
}

} // namespace coopdyna
