#include "learning/SymmetricTransform.h"

#include <algorithm>

namespace coopdyna {

std::vector<char> knownDeadEnds(const WorldModel& model, Cell home, Cell goal) {
    const GridShape shape = model.shape();
    const int n = shape.cellCount();
    std::vector<char> deadEnd(n, 0);
    if (!shape.contains(home) || !shape.contains(goal) || home == goal) return deadEnd;
    const int s = shape.indexOf(home), t = shape.indexOf(goal);
    auto open = [&](int i) { return !model.knownObstacle(i); };
    // Neighbour k of cell i: 0..3 the grid moves, 4 the added edge s-t. -1 where there is none.
    auto next = [&](int i, int k) -> int {
        if (k == kActionCount) return i == s ? t : (i == t ? s : -1);
        const Cell c = neighbour(shape.cellAt(i), static_cast<Action>(k));
        if (!shape.contains(c)) return -1;
        const int j = shape.indexOf(c);
        return open(j) ? j : -1;
    };
    // The edge k of i seen from its other end (to skip only the edge a DFS came in by).
    auto reverse = [](int k) {
        return k == kActionCount ? k : index(opposite(static_cast<Action>(k)));
    };

    // Iterative Tarjan (Hopcroft-Tarjan) with an edge stack, from s.
    std::vector<int> disc(n, -1), low(n, 0);
    struct Frame {
        int cell;
        int inEdge; // the edge kind it was entered by, -1 for the root
        int nextK;
    };
    struct Edge {
        int from, to, kind;
    };
    std::vector<Frame> stack;
    std::vector<Edge> edges;
    std::vector<char> onPath(n, 0);
    int time = 0;
    disc[s] = low[s] = time++;
    stack.push_back({s, -1, 0});
    while (!stack.empty()) {
        Frame& f = stack.back();
        const int u = f.cell;
        if (f.nextK <= kActionCount) {
            const int k = f.nextK++;
            const int v = next(u, k);
            if (v < 0 || (f.inEdge >= 0 && k == reverse(f.inEdge))) continue;
            if (disc[v] < 0) {
                edges.push_back({u, v, k});
                disc[v] = low[v] = time++;
                stack.push_back({v, k, 0});
            } else if (disc[v] < disc[u]) {
                edges.push_back({u, v, k}); // a back edge
                low[u] = std::min(low[u], disc[v]);
            }
            continue;
        }
        // u is done: report its block to the parent.
        stack.pop_back();
        if (stack.empty()) break;
        const int p = stack.back().cell;
        low[p] = std::min(low[p], low[u]);
        if (low[u] >= disc[p]) {
            // The edges down to (p, u) form one block.
            bool hasST = false;
            std::vector<int> cells;
            while (!edges.empty()) {
                const Edge e = edges.back();
                edges.pop_back();
                if (e.kind == kActionCount) hasST = true;
                cells.push_back(e.from);
                cells.push_back(e.to);
                if (e.from == p && e.to == u) break;
            }
            if (hasST)
                for (int c : cells)
                    onPath[c] = 1;
        }
    }
    for (int i = 0; i < n; ++i)
        deadEnd[i] = open(i) && !onPath[i] && disc[i] >= 0;
    return deadEnd;
}

std::optional<PolicyEntry> transformPartner(const WorldModel& model, PolicyEntry entry,
                                            const std::vector<char>& deadEnds) {
    const Cell n = neighbour(entry.cell, entry.action);
    if (model.blocks(n)) return std::nullopt;
    if (!deadEnds.empty()) {
        const GridShape& shape = model.shape();
        if (deadEnds[shape.indexOf(entry.cell)] || deadEnds[shape.indexOf(n)]) return std::nullopt;
    }
    return PolicyEntry{n, opposite(entry.action)};
}

void transformPolicy(PolicyTable& policy, const WorldModel& model,
                     const std::vector<char>& deadEnds) {
    const GridShape shape = policy.shape();
    const PolicyTable old = policy; // the paper's auxiliary table policy(i, j)
    for (int i = 0; i < shape.cellCount(); ++i) {
        if (model.knownObstacle(i)) continue;
        const Cell x = shape.cellAt(i);
        for (Action a : kAllActions)
            if (auto partner = transformPartner(model, {x, a}, deadEnds))
                policy.set(i, a, old.value(partner->cell, partner->action));
    }
}

} // namespace coopdyna
