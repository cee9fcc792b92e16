// What a run is doing (idle, running, paused, finished, stopped, held by an E-STOP), as every
// backend reports it and every view shows it.
#pragma once

#include <QMetaType>

namespace coopdyna {

enum class EngineState { Idle, Running, Paused, Finished, Stopped, EmergencyStopped };

const char* engineStateName(EngineState state);

} // namespace coopdyna

Q_DECLARE_METATYPE(coopdyna::EngineState)
