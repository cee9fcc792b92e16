// The policy table w[x][a] of Dyna-PI and its Boltzmann action choice, eq. (1).
#pragma once

#include "grid/GridTypes.h"
#include "random/Random.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

namespace coopdyna {

class PolicyTable {
public:
    PolicyTable() = default;
    explicit PolicyTable(GridShape shape)
        : shape_(shape), w_(shape.cellCount()),
          weight_(shape.cellCount(), {1.0f, 1.0f, 1.0f, 1.0f}) {}

    const GridShape& shape() const { return shape_; }
    float value(Cell x, Action a) const { return w_[shape_.indexOf(x)][index(a)]; }
    float value(int cellIndex, Action a) const { return w_[cellIndex][index(a)]; }
    const std::array<float, kActionCount>& row(int cellIndex) const { return w_[cellIndex]; }
    // The Boltzmann weights e^w of a row (kept in step with it): eq. (1) without an exponential.
    const std::array<float, kActionCount>& weights(int cellIndex) const {
        return weight_[cellIndex];
    }
    void set(Cell x, Action a, float v) { set(shape_.indexOf(x), a, v); }
    // Values are kept with their Boltzmann weights e^w, so that a draw needs no exponential; the
    // caller keeps |w| within the policy limit (<= 80), where e^w cannot overflow a float.
    void set(int cellIndex, Action a, float v) {
        w_[cellIndex][index(a)] = v;
        weight_[cellIndex][index(a)] = std::exp(v);
    }

    // p{a|x} = e^{w_xa} / sum_j e^{w_xj}, eq. (1), in double precision with the largest value
    // subtracted first.
    std::array<double, kActionCount> probabilities(int cellIndex) const {
        const auto& w = w_[cellIndex];
        const float top = *std::max_element(w.begin(), w.end());
        std::array<double, kActionCount> p{};
        double sum = 0;
        for (int a = 0; a < kActionCount; ++a)
            sum += p[a] = std::exp(static_cast<double>(w[a] - top));
        for (double& v : p)
            v /= sum;
        return p;
    }

    // One draw from eq. (1), from a uniform number u in [0, 1): the planner's inner loop.
    Action choose(int cellIndex, float u) const {
        const auto& e = weight_[cellIndex];
        const float s0 = e[0], s1 = s0 + e[1], s2 = s1 + e[2], s3 = s2 + e[3];
        const float t = u * s3;
        if (t < s0) return Action::Left;
        if (t < s1) return Action::Right;
        if (t < s2) return Action::Up;
        return Action::Down;
    }
    Action choose(int cellIndex, Random& rng) const {
        return choose(cellIndex, static_cast<float>(rng.uniform()));
    }

    // A draw from eq. (1) with the values divided by `temperature` (>= 1): the revisit rule of
    // docs/learning-rules.md; temperature 1 is eq. (1) itself.
    Action choose(int cellIndex, Random& rng, float temperature) const {
        if (temperature <= 1.0f) return choose(cellIndex, rng);
        const auto& w = w_[cellIndex];
        const float top = *std::max_element(w.begin(), w.end());
        const float k = 1.0f / temperature;
        const float e0 = std::exp((w[0] - top) * k), e1 = std::exp((w[1] - top) * k);
        const float e2 = std::exp((w[2] - top) * k), e3 = std::exp((w[3] - top) * k);
        const float t = static_cast<float>(rng.uniform()) * (e0 + e1 + e2 + e3);
        if (t < e0) return Action::Left;
        if (t < e0 + e1) return Action::Right;
        if (t < e0 + e1 + e2) return Action::Up;
        return Action::Down;
    }

    // The action with the largest value, if that value is positive (the paper's arrows, Fig. 1).
    std::optional<Action> arrow(int cellIndex) const {
        const auto& w = w_[cellIndex];
        int best = 0;
        for (int a = 1; a < kActionCount; ++a)
            if (w[a] > w[best]) best = a;
        if (w[best] <= 0) return std::nullopt;
        return static_cast<Action>(best);
    }

    friend bool operator==(const PolicyTable& a, const PolicyTable& b) {
        return a.shape_ == b.shape_ && a.w_ == b.w_;
    }

private:
    GridShape shape_;
    std::vector<std::array<float, kActionCount>> w_;
    std::vector<std::array<float, kActionCount>> weight_; // e^w, kept in step with w_
};

} // namespace coopdyna
