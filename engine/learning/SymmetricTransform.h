// The policy transformation of the symmetric algorithm (paper, section 2.2).
#pragma once

#include "learning/PolicyTable.h"
#include "learning/WorldModel.h"

namespace coopdyna {

// For every cell x that the model does not know to be an obstacle and every action a: the new
// w[x][a] is the old w[neighbour(x,a)][opposite(a)] where that neighbour is inside the grid and not a
// known obstacle; otherwise w[x][a] is unchanged. Away from obstacles it is its own inverse.
void transformPolicy(PolicyTable& policy, const WorldModel& model);

// The pairing the transformation uses, for one entry: the (cell, action) whose value w[x][a] takes,
// or nullopt when the entry keeps its own value.
struct PolicyEntry {
    Cell cell;
    Action action;
    friend bool operator==(PolicyEntry, PolicyEntry) = default;
};
std::optional<PolicyEntry> transformPartner(const WorldModel& model, PolicyEntry entry);

} // namespace coopdyna
