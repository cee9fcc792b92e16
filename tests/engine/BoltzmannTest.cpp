// Eq. (1) drawn exactly: the frequency of every action at preference gaps 0 to 60 (both the cached
// fast path and the exact draw), the fast path's exactness measured over its whole uniform grid,
// and the full-precision uniform number.
#include "learning/PolicyTable.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace coopdyna;

namespace {

// A row with gap g between its largest and smallest value and shares that differ (so that a draw
// that gives one action's share to another fails): {0, -1, -g/2, -g}, rotated by `shift` so the
// rare actions sit in different slots. Gap 0: all four equal.
std::array<float, kActionCount> rowWithGap(float gap, int shift) {
    std::array<float, kActionCount> base{0.0f, -1.0f, -gap / 2, -gap};
    if (gap == 0) base = {0.0f, 0.0f, 0.0f, 0.0f};
    std::array<float, kActionCount> out{};
    for (int a = 0; a < kActionCount; ++a)
        out[(a + shift) % kActionCount] = base[a];
    return out;
}

// Each action's observed share within 4 standard errors of eq. (1) (computed here, in long double,
// independently of PolicyTable).
template <typename Draw>
void expectEquationOne(const std::array<float, kActionCount>& w, Draw draw, int draws,
                       const char* what) {
    long double sum = 0;
    for (float v : w)
        sum += std::exp(static_cast<long double>(v));
    int counts[kActionCount] = {};
    for (int i = 0; i < draws; ++i)
        ++counts[index(draw())];
    for (int a = 0; a < kActionCount; ++a) {
        const double p = static_cast<double>(std::exp(static_cast<long double>(w[a])) / sum);
        const double se = std::sqrt(p * (1 - p) / draws);
        EXPECT_LE(std::abs(counts[a] / double(draws) - p), 4 * se + 1e-300)
            << what << ": action " << a << " drawn " << counts[a] << " of " << draws
            << " times, eq. (1) gives p = " << p << " (row " << w[0] << " " << w[1] << " " << w[2]
            << " " << w[3] << ")";
    }
}

} // namespace

TEST(Boltzmann, FrequenciesMatchEquationOneAtEveryGap) {
    const int draws = 1000000;
    int shift = 0;
    for (float gap : {0.0f, 8.0f, 16.0f, 20.0f, 30.0f, 60.0f}) {
        const auto w = rowWithGap(gap, shift++);
        PolicyTable table(GridShape(1, 1));
        for (Action a : kAllActions)
            table.set(0, a, w[index(a)]);
        // Gaps up to 18 take the cached fast path, wider rows the exact draw.
        EXPECT_EQ(table.fastRow(0), gap <= PolicyTable::kFastSpread) << "gap " << gap;
        Random rng(1000 + static_cast<int>(gap));
        expectEquationOne(
            w, [&] { return table.choose(0, rng); }, draws, "PolicyTable::choose");
        // The exact draw on its own, on every row (the fast rows too).
        Random exact(2000 + static_cast<int>(gap));
        expectEquationOne(
            w,
            [&] {
                return drawBoltzmann({w[0], w[1], w[2], w[3]}, exact);
            },
            draws, "drawBoltzmann");
    }
}

TEST(Boltzmann, RaisedTemperatureIsEquationOneOfTheScaledValues) {
    PolicyTable table(GridShape(1, 1));
    const auto w = rowWithGap(60.0f, 1);
    for (Action a : kAllActions)
        table.set(0, a, w[index(a)]);
    Random rng(5);
    const float t = 6.0f;
    const std::array<float, kActionCount> scaled{w[0] / t, w[1] / t, w[2] / t, w[3] / t};
    expectEquationOne(
        scaled, [&] { return table.choose(0, rng, t); }, 400000, "temperature 6");
}

// The fast path is exact to 1e-6 relative wherever it is used: its share of each action is the
// measure of the uniform grid u = k 2^-53 that maps to the action (found by bisection, the map is
// monotone in u), compared with eq. (1) in long double.
TEST(Boltzmann, FastPathIsExactToOneMillionthWhereItIsUsed) {
    const std::vector<std::array<float, kActionCount>> rows{
        {0, 0, 0, 0},  {8, -8, -8, -8},   {-8, 8, 8, 8},    {9, -9, -9, 9},  {0, -18, -18, -18},
        {18, 0, 0, 0}, {1.5f, -3, 7, -2}, {-8, -8, -8, -8}, {80, 62, 62, 70}};
    for (const auto& w : rows) {
        PolicyTable table(GridShape(1, 1));
        for (Action a : kAllActions)
            table.set(0, a, w[index(a)]);
        ASSERT_TRUE(table.fastRow(0));
        const std::uint64_t grid = 1ull << 53;
        // first[k]: the smallest grid point that maps to an action > k - 1.
        std::array<std::uint64_t, kActionCount + 1> first{};
        first[kActionCount] = grid;
        for (int k = 1; k < kActionCount; ++k) {
            std::uint64_t lo = 0, hi = grid;
            while (lo < hi) {
                const std::uint64_t mid = lo + (hi - lo) / 2;
                if (index(table.chooseFast(0, static_cast<double>(mid) * 0x1.0p-53)) >= k)
                    hi = mid;
                else
                    lo = mid + 1;
            }
            first[k] = lo;
        }
        long double sum = 0;
        for (float v : w)
            sum += std::exp(static_cast<long double>(v));
        for (int a = 0; a < kActionCount; ++a) {
            const long double share =
                static_cast<long double>(first[a + 1] - first[a]) / static_cast<long double>(grid);
            const long double p = std::exp(static_cast<long double>(w[a])) / sum;
            EXPECT_LE(std::abs(share / p - 1), 1e-6L)
                << "row " << w[0] << " " << w[1] << " " << w[2] << " " << w[3] << " action " << a
                << ": share " << static_cast<double>(share) << ", eq. (1) "
                << static_cast<double>(p);
        }
    }
}

TEST(Boltzmann, RowsWiderThanTheFastSpreadTakeTheExactDraw) {
    PolicyTable table(GridShape(1, 2));
    table.set(0, Action::Left, 9.0f);
    table.set(0, Action::Right, -9.0f);
    EXPECT_TRUE(table.fastRow(0));
    table.set(0, Action::Right, -9.5f); // spread 18.5
    EXPECT_FALSE(table.fastRow(0));
    table.set(0, Action::Right, 0.0f);
    EXPECT_TRUE(table.fastRow(0));
    table.set(1, Action::Up, 200.0f); // beyond any float cache: still a valid draw
    Random rng(3);
    for (int i = 0; i < 1000; ++i)
        EXPECT_EQ(table.choose(1, rng), Action::Up);
}

TEST(Boltzmann, FineUniformIsBelowOneAndFineNearZero) {
    Random rng(11);
    int belowTiny = 0, belowHalf = 0;
    const int n = 2000000;
    for (int i = 0; i < n; ++i) {
        const double u = rng.uniformFine();
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
        belowHalf += u < 0.5;
        belowTiny += u < 1e-5;
    }
    EXPECT_NEAR(belowHalf / double(n), 0.5, 4 * std::sqrt(0.25 / n));
    EXPECT_NEAR(belowTiny / double(n), 1e-5, 4 * std::sqrt(1e-5 / n));
    // Full precision near 0: below 2^-11 the values have bits finer than 2^-53 (a 53-bit grid,
    // u = k 2^-53, would have none), so P(u < r) stays r for the smallest r.
    Random r2(12);
    int small = 0, finer = 0;
    for (int i = 0; i < 400000; ++i) {
        const double u = r2.uniformFine();
        if (u >= 0x1.0p-11) continue;
        ++small;
        const double scaled = u * 0x1.0p53;
        finer += scaled != std::floor(scaled);
    }
    EXPECT_GT(small, 100);
    EXPECT_GT(finer, small * 9 / 10);
}

TEST(Boltzmann, LargeValuesDoNotOverflow) {
    PolicyTable table(GridShape(1, 1));
    table.set(0, Action::Left, 800.0f);
    table.set(0, Action::Right, 799.0f);
    table.set(0, Action::Up, -800.0f);
    table.set(0, Action::Down, -800.0f);
    const auto p = table.probabilities(0);
    EXPECT_NEAR(p[0], 1 / (1 + std::exp(-1.0)), 1e-9);
    Random rng(1);
    int left = 0;
    for (int i = 0; i < 10000; ++i)
        left += table.choose(0, rng) == Action::Left;
    EXPECT_GT(left, 6800);
    EXPECT_LT(left, 7800);
}

TEST(Boltzmann, ArrowIsTheLargestPositiveValue) {
    PolicyTable table(GridShape(1, 2));
    table.set(0, Action::Up, 2.0f);
    table.set(0, Action::Down, 1.0f);
    EXPECT_EQ(table.arrow(0), Action::Up);
    table.set(1, Action::Up, -2.0f);
    EXPECT_FALSE(table.arrow(1)); // all zero or negative: no arrow (Figure 1)
}
