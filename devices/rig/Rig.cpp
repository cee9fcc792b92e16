#include "rig/Rig.h"

namespace coopdyna::rig {

Rig::~Rig() = default;

} // namespace coopdyna::rig
