#include "team/JointPathSearch.h"

#include <algorithm>
#include <array>
#include <deque>
#include <unordered_map>

namespace coopdyna {

namespace {

constexpr int kMaxJointRobots = 4;
using JointState = std::array<int, kMaxJointRobots>; // cell indices; -1 for unused slots

} // namespace

std::vector<std::vector<Cell>> findJointPath(const JointSearchProblem& problem) {
    const int k = static_cast<int>(problem.robots.size());
    if (k < 1 || k > kMaxJointRobots) return {};
    const GridShape shape = problem.shape;
    std::unordered_map<int, int> blocked;
    for (Cell c : problem.fixed)
        if (shape.contains(c)) blocked.emplace(shape.indexOf(c), 1);
    auto passableByAny = [&](int cell) {
        if (blocked.contains(cell)) return false;
        for (const JointSearchRobot& r : problem.robots)
            if (r.passable[cell]) return true;
        return false;
    };

    // The search area: the cells nearest to the robots (breadth-first), at most `maxCells`, so
    // that the joint states fit a dense table.
    std::vector<int> local;                  // local index -> cell index
    std::unordered_map<int, int> localIndex; // cell index -> local index
    std::deque<int> frontier;
    for (const JointSearchRobot& r : problem.robots) {
        const int c = shape.indexOf(r.start);
        if (localIndex.emplace(c, static_cast<int>(local.size())).second) {
            local.push_back(c);
            frontier.push_back(c);
        }
    }
    const int maxCells = std::max<int>(static_cast<int>(local.size()), problem.maxCells);
    while (!frontier.empty() && static_cast<int>(local.size()) < maxCells) {
        const Cell c = shape.cellAt(frontier.front());
        frontier.pop_front();
        for (Action a : kAllActions) {
            const Cell n = neighbour(c, a);
            if (!shape.contains(n)) continue;
            const int ni = shape.indexOf(n);
            if (!passableByAny(ni) || localIndex.contains(ni)) continue;
            localIndex.emplace(ni, static_cast<int>(local.size()));
            local.push_back(ni);
            frontier.push_back(ni);
            if (static_cast<int>(local.size()) >= maxCells) break;
        }
    }
    const int m = static_cast<int>(local.size());
    // Per robot and local cell: the local cells it can be in next (itself first: waiting).
    std::vector<std::vector<std::array<int, 5>>> moves(k, std::vector<std::array<int, 5>>(m));
    std::vector<std::vector<int>> moveCount(k, std::vector<int>(m, 1));
    for (int i = 0; i < k; ++i)
        for (int l = 0; l < m; ++l) {
            moves[i][l][0] = l;
            const Cell c = shape.cellAt(local[l]);
            for (Action a : kAllActions) {
                const Cell n = neighbour(c, a);
                if (!shape.contains(n)) continue;
                const auto it = localIndex.find(shape.indexOf(n));
                if (it == localIndex.end() || !problem.robots[i].passable[local[it->second]])
                    continue;
                moves[i][l][moveCount[i][l]++] = it->second;
            }
        }
    auto accepted = [&](int i, int l) {
        const auto& accept = problem.robots[i].accept;
        return accept.empty() || accept[local[l]] != 0;
    };

    std::size_t states = 1;
    for (int i = 0; i < k; ++i)
        states *= static_cast<std::size_t>(m);
    auto encode = [&](const JointState& s) {
        std::size_t v = 0;
        for (int i = k - 1; i >= 0; --i)
            v = v * static_cast<std::size_t>(m) + static_cast<std::size_t>(s[i]);
        return v;
    };
    auto decode = [&](std::size_t v) {
        JointState s{-1, -1, -1, -1};
        for (int i = 0; i < k; ++i) {
            s[i] = static_cast<int>(v % static_cast<std::size_t>(m));
            v /= static_cast<std::size_t>(m);
        }
        return s;
    };
    JointState start{-1, -1, -1, -1};
    for (int i = 0; i < k; ++i)
        start[i] = localIndex.at(shape.indexOf(problem.robots[i].start));
    auto done = [&](const JointState& s) {
        for (int i = 0; i < k; ++i)
            if (!accepted(i, s[i])) return false;
        return true;
    };
    if (done(start)) return {};

    constexpr std::uint32_t kUnseen = 0xFFFFFFFFu;
    std::vector<std::uint32_t> parent(states, kUnseen); // dense: state -> the state it came from
    std::deque<std::size_t> open;
    const std::size_t startKey = encode(start);
    parent[startKey] = static_cast<std::uint32_t>(startKey);
    open.push_back(startKey);
    int expanded = 0;
    while (!open.empty() && expanded < problem.nodeLimit) {
        const std::size_t key = open.front();
        open.pop_front();
        ++expanded;
        const JointState s = decode(key);
        std::array<int, kMaxJointRobots> count{1, 1, 1, 1};
        for (int i = 0; i < k; ++i)
            count[i] = moveCount[i][s[i]];
        std::array<int, kMaxJointRobots> pick{0, 0, 0, 0};
        for (;;) { // odometer over the joint options (at most 5^4)
            JointState next{-1, -1, -1, -1};
            for (int i = 0; i < k; ++i)
                next[i] = moves[i][s[i]][pick[i]];
            bool valid = next != s;
            for (int i = 0; i < k && valid; ++i)
                for (int j = i + 1; j < k && valid; ++j)
                    if (next[i] == next[j] || (next[i] == s[j] && next[j] == s[i])) valid = false;
            if (valid) {
                const std::size_t nk = encode(next);
                if (parent[nk] == kUnseen) {
                    parent[nk] = static_cast<std::uint32_t>(key);
                    if (done(next)) {
                        std::vector<std::vector<Cell>> path;
                        for (std::size_t at = nk; at != startKey; at = parent[at]) {
                            const JointState js = decode(at);
                            std::vector<Cell> joint(k);
                            for (int i = 0; i < k; ++i)
                                joint[i] = shape.cellAt(local[js[i]]);
                            path.push_back(std::move(joint));
                        }
                        std::reverse(path.begin(), path.end());
                        return path;
                    }
                    open.push_back(nk);
                }
            }
            int i = 0;
            while (i < k && ++pick[i] == count[i])
                pick[i++] = 0;
            if (i == k) break;
        }
    }
    return {};
}

} // namespace coopdyna
