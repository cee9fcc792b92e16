#include "rig/RigHolds.h"

#include "grid/MazeChange.h"

namespace coopdyna::rig {

const char* pauseCauseName(PauseCause cause) {
    switch (cause) {
    case PauseCause::None:
        return "running";
    case PauseCause::EmergencyStop:
        return "emergency stop";
    case PauseCause::OperatorPause:
        return "paused by the operator";
    case PauseCause::LinkLost:
        return "radio link lost";
    case PauseCause::TrackingLost:
        return "tracking lost";
    case PauseCause::Placement:
        return "waiting for the robots to be placed";
    }
    return "?";
}

std::optional<RunCause> runCauseOf(PauseCause cause) {
    switch (cause) {
    case PauseCause::None:
        return std::nullopt;
    case PauseCause::EmergencyStop:
        return RunCause::EmergencyStop;
    case PauseCause::OperatorPause:
        return RunCause::OperatorPause;
    case PauseCause::LinkLost:
        return RunCause::LinkLost;
    case PauseCause::TrackingLost:
        return RunCause::TrackingLost;
    case PauseCause::Placement:
        return RunCause::Placement;
    }
    return std::nullopt;
}

bool RigHolds::update(const std::vector<std::optional<Cell>>& seen, bool linkUp, bool finished,
                      const InPlace& inPlace, const Believed& believed) {
    const int n = static_cast<int>(seen.size());
    seen_ = seen;
    // Every robot must be seen, parked ones too: an unseen robot may be anywhere.
    lost_.clear();
    for (int r = 0; r < n; ++r)
        if (!seen[static_cast<std::size_t>(r)]) lost_.push_back(r);
    const bool tracked = lost_.empty();
    // The end of an outage (the link and every robot back): while the trial waited, a robot may
    // have been moved (carried off, or a restarted simulator put it at its home). Before anything
    // drives on, every robot must stand where its agent believes it is (as after a resume).
    if (outage_ && linkUp && tracked && !emergencyStop_ && !awaitPlacement_ && !finished) {
        for (int r = 0; r < n; ++r)
            if (!inPlace(r, seen[static_cast<std::size_t>(r)])) {
                awaitPlacement_ = true;
                placementAfterOutage_ = true;
                break;
            }
    }
    // A resumed trial: the learned tables say where each robot stands; a real robot elsewhere
    // would make every later step wrong, so none drives until all are in place.
    if (awaitPlacement_) {
        misplaced_.clear();
        for (int r = 0; r < n; ++r) {
            const std::optional<Cell>& at = seen[static_cast<std::size_t>(r)];
            if (inPlace(r, at)) continue;
            misplaced_.push_back("robot " + std::to_string(r + 1) +
                                 (at ? " is in " + cellText(*at) : std::string(" is not seen")) +
                                 "; place it in " + cellText(believed(r))); // "(row, column)"
        }
        if (misplaced_.empty()) {
            awaitPlacement_ = false;
            placementAfterOutage_ = false;
        }
    }
    causes_.clear();
    if (emergencyStop_) causes_.push_back(PauseCause::EmergencyStop);
    if (operatorPause_) causes_.push_back(PauseCause::OperatorPause);
    if (!linkUp) causes_.push_back(PauseCause::LinkLost);
    if (awaitPlacement_) causes_.push_back(PauseCause::Placement);
    if (!tracked) causes_.push_back(PauseCause::TrackingLost);
    const PauseCause was = pause_;
    pause_ = causes_.empty() ? PauseCause::None : causes_.front();
    outage_ = pause_ == PauseCause::LinkLost || pause_ == PauseCause::TrackingLost ||
              (outage_ && pause_ != PauseCause::None && pause_ != PauseCause::Placement);
    return pause_ != was;
}

std::string RigHolds::reason() const {
    std::string reason = pauseCauseName(pause_);
    if (pause_ == PauseCause::Placement) {
        for (const std::string& line : misplaced_)
            reason += "; " + line;
        return reason;
    }
    if (pause_ != PauseCause::TrackingLost || lost_.empty()) return reason;
    reason += lost_.size() == 1 ? ": robot " : ": robots ";
    for (std::size_t i = 0; i < lost_.size(); ++i)
        reason += (i ? ", " : "") + std::to_string(lost_[i] + 1);
    return reason;
}

void RigHolds::restart(bool holdUntilPlaced) {
    awaitPlacement_ = holdUntilPlaced;
    placementAfterOutage_ = false;
    outage_ = false;
    misplaced_.clear();
}

void RigHolds::placed() {
    awaitPlacement_ = false;
    placementAfterOutage_ = false;
    misplaced_.clear();
}

} // namespace coopdyna::rig
