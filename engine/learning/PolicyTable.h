// The policy table w[x][a] of Dyna-PI and its Boltzmann action choice, eq. (1).
#pragma once

#include "grid/GridTypes.h"
#include "random/Random.h"

#include <array>
#include <cmath>
#include <vector>

namespace coopdyna {

class PolicyTable {
public:
    PolicyTable() = default;
    explicit PolicyTable(GridShape shape) : shape_(shape), w_(shape.cellCount()) {}

    const GridShape& shape() const { return shape_; }
    float value(Cell x, Action a) const { return w_[shape_.indexOf(x)][index(a)]; }
    float value(int cellIndex, Action a) const { return w_[cellIndex][index(a)]; }
    void set(Cell x, Action a, float v) { w_[shape_.indexOf(x)][index(a)] = v; }
    void set(int cellIndex, Action a, float v) { w_[cellIndex][index(a)] = v; }
    const std::array<float, kActionCount>& row(int cellIndex) const { return w_[cellIndex]; }
    std::array<float, kActionCount>& row(int cellIndex) { return w_[cellIndex]; }

    // p{a|x} = e^{w_xa} / sum_j e^{w_xj}, eq. (1), with the largest value subtracted first so that
    // large policy values cannot overflow.
    std::array<double, kActionCount> probabilities(int cellIndex) const {
        const auto& w = w_[cellIndex];
        const float top = std::max(std::max(w[0], w[1]), std::max(w[2], w[3]));
        std::array<double, kActionCount> p{};
        double sum = 0;
        for (int a = 0; a < kActionCount; ++a) sum += p[a] = std::exp(static_cast<double>(w[a] - top));
        for (double& v : p) v /= sum;
        return p;
    }

    // One draw from eq. (1). Float arithmetic on purpose: this is the planner's inner loop.
    Action choose(int cellIndex, Random& rng) const {
        const auto& w = w_[cellIndex];
        const float top = std::max(std::max(w[0], w[1]), std::max(w[2], w[3]));
        const float e0 = std::exp(w[0] - top), e1 = std::exp(w[1] - top);
        const float e2 = std::exp(w[2] - top), e3 = std::exp(w[3] - top);
        return pick(e0, e1, e2, e3, rng);
    }

    // A draw from eq. (1) with the values divided by `temperature` (>= 1): the revisit rule of
    // docs/learning-rules.md; temperature 1 is eq. (1) itself.
    Action choose(int cellIndex, Random& rng, float temperature) const {
        if (temperature <= 1.0f) return choose(cellIndex, rng);
        const auto& w = w_[cellIndex];
        const float top = std::max(std::max(w[0], w[1]), std::max(w[2], w[3]));
        const float k = 1.0f / temperature;
        return pick(std::exp((w[0] - top) * k), std::exp((w[1] - top) * k),
                    std::exp((w[2] - top) * k), std::exp((w[3] - top) * k), rng);
    }

private:
    static Action pick(float e0, float e1, float e2, float e3, Random& rng) {
        const float u = static_cast<float>(rng.uniform()) * (e0 + e1 + e2 + e3);
        if (u < e0) return Action::Left;
        if (u < e0 + e1) return Action::Right;
        if (u < e0 + e1 + e2) return Action::Up;
        return Action::Down;
    }

public:

    // The action with the largest value, if that value is positive (the paper's arrows, Fig. 1).
    std::optional<Action> arrow(int cellIndex) const {
        const auto& w = w_[cellIndex];
        int best = 0;
        for (int a = 1; a < kActionCount; ++a)
            if (w[a] > w[best]) best = a;
        if (w[best] <= 0) return std::nullopt;
        return static_cast<Action>(best);
    }

    friend bool operator==(const PolicyTable&, const PolicyTable&) = default;

private:
    GridShape shape_;
    std::vector<std::array<float, kActionCount>> w_;
};

} // namespace coopdyna
