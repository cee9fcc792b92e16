// Where the rig's supervisor gets robot poses from: the tracker on real hardware, the simulation
// here.
#pragma once

#include "geometry/GroundPose.h"

#include <optional>
#include <vector>

namespace coopdyna::rig {

class PoseSource {
public:
    virtual ~PoseSource() = default;
    // One pose per robot (0-based) as tracked at time `now` (s); nullopt where tracking lost it.
    virtual std::vector<std::optional<GroundPose>> poses(double now) = 0;
};

} // namespace coopdyna::rig
