// The operator's words for a run's typed cause (files/RunCause.h: why a run is paused, stopped or
// held, shared by the grid executor, the simulated rig and the hardware rig): the state label and
// the banner lines are written from it here, and nowhere else.
#pragma once

#include "files/RunCause.h"

#include <QMetaType>
#include <QString>
#include <optional>
#include <string>
#include <vector>

namespace coopdyna {

enum class EngineState; // RunState.h

// An active cause and what the operator needs to know about it ("robot 2", the placement lines,
// the camera's error): empty when the cause says it all.
struct RunCauseNotice {
    RunCause cause;
    std::string detail;
    bool operator==(const RunCauseNotice&) const = default;
};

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
