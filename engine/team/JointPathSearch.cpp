#include "team/JointPathSearch.h"

#include <algorithm>
#include <array>
#include <deque>
#include <unordered_map>

namespace coopdyna {

namespace {

constexpr int kMaxRobots = 3;
using JointState = std::array<int, kMaxRobots>; // cell indices; -1 for unused slots

} // namespace

std::vector<std::vector<Cell>> findJointPath(const JointSearchProblem& problem) {
    const int k = static_cast<int>(problem.robots.size());
    if (k < 1 || k > kMaxRobots) return {};
    const GridShape shape = problem.shape;
    const auto cells = static_cast<std::uint64_t>(shape.cellCount());
    auto key = [&](const JointState& s) {
        std::uint64_t v = 0;
        for (int i = k - 1; i >= 0; --i) v = v * cells + static_cast<std::uint64_t>(s[i]);
        return v;
    };
    auto done = [&](const JointState& s) {
        for (int i = 0; i < k; ++i) {
            const auto& accept = problem.robots[i].accept;
            if (!accept.empty() && !accept[s[i]]) return false;
        }
        return true;
    };
    std::vector<std::uint8_t> blocked(shape.cellCount(), 0);
    for (Cell c : problem.fixed)
        if (shape.contains(c)) blocked[shape.indexOf(c)] = 1;

    JointState start{-1, -1, -1};
    for (int i = 0; i < k; ++i) start[i] = shape.indexOf(problem.robots[i].start);
    if (done(start)) return {};

    // Each robot's options from a cell: stay, or one of the four moves.
    auto options = [&](int robot, int from, std::array<int, 5>& out) {
        int count = 0;
        out[count++] = from;
        const Cell c = shape.cellAt(from);
        for (Action a : kAllActions) {
            const Cell n = neighbour(c, a);
            if (!shape.contains(n)) continue;
            const int ni = shape.indexOf(n);
            if (blocked[ni] || !problem.robots[robot].passable[ni]) continue;
            out[count++] = ni;
        }
        return count;
    };

    std::unordered_map<std::uint64_t, std::uint64_t> parent; // state -> the state it came from
    std::unordered_map<std::uint64_t, JointState> states;
    std::deque<JointState> open;
    const std::uint64_t startKey = key(start);
    parent.emplace(startKey, startKey);
    states.emplace(startKey, start);
    open.push_back(start);
    int expanded = 0;
    while (!open.empty() && expanded < problem.nodeLimit) {
        const JointState s = open.front();
        open.pop_front();
        ++expanded;
        std::array<std::array<int, 5>, kMaxRobots> opt{};
        std::array<int, kMaxRobots> count{1, 1, 1};
        for (int i = 0; i < k; ++i) count[i] = options(i, s[i], opt[i]);
        // Odometer over the joint options (at most 5^3).
        std::array<int, kMaxRobots> pick{0, 0, 0};
        for (;;) {
            JointState next{-1, -1, -1};
            for (int i = 0; i < k; ++i) next[i] = opt[i][pick[i]];
            bool valid = next != s;
            for (int i = 0; i < k && valid; ++i)
                for (int j = i + 1; j < k && valid; ++j)
                    if (next[i] == next[j] || (next[i] == s[j] && next[j] == s[i])) valid = false;
            if (valid) {
                const std::uint64_t nk = key(next);
                if (parent.emplace(nk, key(s)).second) {
                    states.emplace(nk, next);
                    if (done(next)) {
                        std::vector<std::vector<Cell>> path;
                        for (std::uint64_t at = nk; at != startKey; at = parent.at(at)) {
                            const JointState& js = states.at(at);
                            std::vector<Cell> joint(k);
                            for (int i = 0; i < k; ++i) joint[i] = shape.cellAt(js[i]);
                            path.push_back(std::move(joint));
                        }
                        std::reverse(path.begin(), path.end());
                        return path;
                    }
                    open.push_back(next);
                }
            }
            int i = 0;
            while (i < k && ++pick[i] == count[i]) pick[i++] = 0;
            if (i == k) break;
        }
    }
    return {};
}

} // namespace coopdyna
