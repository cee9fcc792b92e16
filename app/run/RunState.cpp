#include "RunState.h"

namespace coopdyna {

const char* engineStateName(EngineState state) {
    switch (state) {
    case EngineState::Idle:
        return "ready";
    case EngineState::Running:
        return "running";
    case EngineState::Paused:
        return "paused";
    case EngineState::Finished:
        return "finished";
    case EngineState::Stopped:
        return "stopped";
    case EngineState::EmergencyStopped:
        return "E-STOP";
    }
    return "?";
}

} // namespace coopdyna
