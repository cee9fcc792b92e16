// Where the rig's supervisor gets robot poses from: the tracker on real hardware, the simulation
// here.
#pragma once

#include "geometry/GroundPose.h"

#include <optional>
#include <string>
#include <vector>

namespace coopdyna::rig {

class PoseSource {
public:
    virtual ~PoseSource() = default;
    // One pose per robot (0-based) as tracked at time `now` (s); nullopt where tracking lost it.
    virtual std::vector<std::optional<GroundPose>> poses(double now) = 0;
    // Why the source itself failed at the last poses() call (its camera stalled or gone), for the
    // operator; empty while it works (then a missing pose means the tracker missed that robot).
    virtual std::string fault() const { return {}; }
    // Steady-clock nanoseconds when the newest frame behind the last poses() was captured (0: not
    // known); the radio stamps the commands computed from it (latency, docs/performance-rig.md).
    virtual long long newestFrameNs() const { return 0; }
};

} // namespace coopdyna::rig
