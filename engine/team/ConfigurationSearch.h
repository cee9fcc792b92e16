// LaCAM (Okumura, AAAI 2023): a depth-first search over the joint configurations of a group of
// robots, with PIBT as the successor generator under lazily added constraints. The yield rule's
// complete fallback when the exact local step finds nothing (docs/team-rules.md).
#pragma once

#include "grid/GridTypes.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace coopdyna {

struct ConfigurationRobot {
    Cell start;
    std::vector<std::uint8_t> passable; // per cell index: may this robot be there
    std::optional<Cell> target;         // where it heads (PIBT's preference); none: indifferent
    bool mustReach = false;             // the search ends when every such robot is on its target
};

struct ConfigurationProblem {
    GridShape shape;
    std::vector<ConfigurationRobot> robots; // at least one; ties everywhere go by this order
    std::vector<Cell> fixed;                // other robots: they stand still during the search
    int nodeLimit = 20000;                  // low-level expansions (one PIBT call each) at most
};

struct ConfigurationPath {
    bool found = false;                   // a goal configuration was reached
    std::vector<std::vector<Cell>> steps; // the joint positions after each step (start excluded)
    int expansions = 0;                   // low-level expansions spent
    int configurations = 0;               // distinct configurations met
};

// Every step moves each robot to a neighbouring cell it may be in, or leaves it; never two robots
// in one cell, never a swap, never a closed ring of robots each stepping into the next one's cell
// (the robots sense the robot ahead, which has not left yet). Deterministic: no randomness, ties by
// robot order, then by staying, then by the order of kAllActions. `found` is false when the search
// space is exhausted (no such plan exists within the passable cells) or the node limit is reached;
// a start that already is a goal gives found with no steps.
ConfigurationPath findConfigurationPath(const ConfigurationProblem& problem);

} // namespace coopdyna
