// The policy transformation of the symmetric algorithm (paper, section 2.2).
#pragma once

#include "learning/PolicyTable.h"
#include "learning/WorldModel.h"

#include <vector>

namespace coopdyna {

// The cells the map shows can lie on no simple path between `home` and `goal` (unknown cells count
// as open): dead ends, and whole regions, loops included, that hang off the way at a single cell.
// One flag per cell. They are found as the cells outside the biconnected component of the edge
// home-goal added to the map's graph (a cell lies on a simple home-goal path exactly when it shares
// a block with that edge).
std::vector<char> knownDeadEnds(const WorldModel& model, Cell home, Cell goal);

// For every cell x that the model does not know to be an obstacle and every action a: the new
// w[x][a] is the old w[neighbour(x,a)][opposite(a)] where that neighbour is inside the grid and not
// a known obstacle; otherwise w[x][a] is unchanged. Away from obstacles it is its own inverse.
// `deadEnds` (from knownDeadEnds; empty: none) are treated like obstacles: their cells keep their
// values and moves into them keep theirs (docs/learning-rules.md, "dead ends").
void transformPolicy(PolicyTable& policy, const WorldModel& model,
                     const std::vector<char>& deadEnds = {});

// The pairing the transformation uses, for one entry: the (cell, action) whose value w[x][a] takes,
// or nullopt when the entry keeps its own value.
struct PolicyEntry {
    Cell cell;
    Action action;
    friend bool operator==(PolicyEntry, PolicyEntry) = default;
};
std::optional<PolicyEntry> transformPartner(const WorldModel& model, PolicyEntry entry,
                                            const std::vector<char>& deadEnds = {});

} // namespace coopdyna
