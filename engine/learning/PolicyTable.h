// The policy table w[x][a] of Dyna-PI and its Boltzmann action choice, eq. (1).
#pragma once

#include "grid/GridTypes.h"
#include "random/Random.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

namespace coopdyna {

// Eq. (1) for any four values: an exact draw (docs/learning-rules.md, "eq. (1)"). The values are
// shifted by their maximum and exponentiated in double precision, the weights are laid out from the
// smallest to the largest, and the uniform number has full precision near 0 (Random::uniformFine),
// so every action's share is eq. (1) to double precision down to probabilities of ~1e-300; an
// action is impossible only where eq. (1) itself underflows a double (a gap above ~745).
inline Action drawBoltzmann(const std::array<double, kActionCount>& values, Random& rng) {
    const double top = std::max(std::max(values[0], values[1]), std::max(values[2], values[3]));
    std::array<double, kActionCount> e{};
    std::array<int, kActionCount> order{0, 1, 2, 3};
    for (int a = 0; a < kActionCount; ++a)
        e[a] = std::exp(values[a] - top);
    // Insertion sort of four: smallest weight first, so the rare actions sit near 0 where the
    // uniform number is finest. Ties keep the action order (the draw stays deterministic).
    for (int i = 1; i < kActionCount; ++i)
        for (int j = i; j > 0 && e[order[j]] < e[order[j - 1]]; --j)
            std::swap(order[j], order[j - 1]);
    double sum = 0;
    for (int k : order)
        sum += e[k];
    const double t = rng.uniformFine() * sum;
    double edge = 0;
    for (int i = 0; i < kActionCount - 1; ++i) {
        edge += e[order[i]];
        if (t < edge) return static_cast<Action>(order[i]);
    }
    return static_cast<Action>(order[kActionCount - 1]);
}

class PolicyTable {
public:
    // Rows whose largest and smallest values differ by at most this much use the cached weights
    // e^w (the fast path). There every action has p >= e^-18 / 4 = 3.8e-9; the cached weights are
    // e^w to a float's rounding (relative 1.2e-7, so p to 2.4e-7), and the 53-bit uniform with
    // double sums adds at most ~8 units of 2^-53 absolute (2.3e-7 relative to 3.8e-9): below 1e-6
    // relative in all (docs/learning-rules.md, "eq. (1)"; BoltzmannTest measures it). Wider rows
    // are drawn by drawBoltzmann(). With the project's bound |w| <= 8 every row is fast.
    static constexpr float kFastSpread = 18.0f;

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
    // Values are kept with their Boltzmann weights e^w and whether the row is fast (above).
    void set(int cellIndex, Action a, float v) {
        auto& w = w_[cellIndex];
        auto& e = weight_[cellIndex];
        w[index(a)] = v;
        const float top = std::max(std::max(w[0], w[1]), std::max(w[2], w[3]));
        const float low = std::min(std::min(w[0], w[1]), std::min(w[2], w[3]));
        // |w| <= 80 keeps e^w within a float. A slow row is marked by a negative first weight.
        if (top - low <= kFastSpread && top <= 80.0f && low >= -80.0f) {
            if (e[0] < 0)
                for (int k = 0; k < kActionCount; ++k)
                    e[k] = std::exp(w[k]);
            else
                e[index(a)] = std::exp(v);
        } else {
            e[0] = -1.0f;
        }
    }
    bool fastRow(int cellIndex) const { return weight_[cellIndex][0] >= 0; }

    // p{a|x} = e^{w_xa} / sum_j e^{w_xj}, eq. (1), in double precision with the largest value
    // subtracted first.
    std::array<double, kActionCount> probabilities(int cellIndex) const {
        const auto& w = w_[cellIndex];
        const double top = *std::max_element(w.begin(), w.end());
        std::array<double, kActionCount> p{};
        double sum = 0;
        for (int a = 0; a < kActionCount; ++a)
            sum += p[a] = std::exp(static_cast<double>(w[a]) - top);
        for (double& v : p)
            v /= sum;
        return p;
    }

    // One draw from eq. (1) on a fast row, from a uniform number u in [0, 1) with 53 random bits:
    // the planner's inner loop. Only exact (1e-6 relative) where fastRow(cellIndex).
    Action chooseFast(int cellIndex, double u) const {
        const auto& e = weight_[cellIndex];
        const double s0 = e[0], s1 = s0 + double(e[1]), s2 = s1 + double(e[2]);
        const double s3 = s2 + double(e[3]);
        const double t = u * s3;
        if (t < s0) return Action::Left;
        if (t < s1) return Action::Right;
        if (t < s2) return Action::Up;
        return Action::Down;
    }
    // One exact draw from eq. (1): the cached weights where they are exact, else drawBoltzmann().
    Action choose(int cellIndex, Random& rng) const {
        if (weight_[cellIndex][0] >= 0) return chooseFast(cellIndex, rng.uniform());
        const auto& w = w_[cellIndex];
        return drawBoltzmann({w[0], w[1], w[2], w[3]}, rng);
    }

    // A draw from eq. (1) with the values divided by `temperature` (>= 1): the revisit rule of
    // docs/learning-rules.md; temperature 1 is eq. (1) itself.
    Action choose(int cellIndex, Random& rng, float temperature) const {
        if (temperature <= 1.0f) return choose(cellIndex, rng);
        const auto& w = w_[cellIndex];
        const double k = 1.0 / temperature;
        return drawBoltzmann({w[0] * k, w[1] * k, w[2] * k, w[3] * k}, rng);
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
    // e^w of fast rows, kept in step with w_; weight_[x][0] < 0 marks a slow row.
    std::vector<std::array<float, kActionCount>> weight_;
};

} // namespace coopdyna
