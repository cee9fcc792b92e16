#include "learning/PolicyTable.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace coopdyna;

TEST(Boltzmann, FrequenciesMatchEquationOne) {
    PolicyTable table(GridShape(1, 1));
    const float w[4] = {0.5f, -1.0f, 1.5f, 0.0f};
    for (Action a : kAllActions)
        table.set(0, a, w[index(a)]);
    double sum = 0;
    for (float v : w)
        sum += std::exp(static_cast<double>(v));
    Random rng(42);
    const int draws = 400000;
    int counts[4] = {};
    for (int i = 0; i < draws; ++i)
        ++counts[index(table.choose(0, rng))];
    const auto p = table.probabilities(0);
    for (int a = 0; a < 4; ++a) {
        const double expected = std::exp(static_cast<double>(w[a])) / sum;
        EXPECT_NEAR(p[a], expected, 1e-12);
        const double sigma = std::sqrt(expected * (1 - expected) / draws);
        EXPECT_NEAR(counts[a] / double(draws), expected, 5 * sigma) << "action " << a;
    }
}

TEST(Boltzmann, LargeValuesDoNotOverflow) {
    PolicyTable table(GridShape(1, 1));
    // The largest values the policy limit allows (|w| <= 80).
    table.set(0, Action::Left, 80.0f);
    table.set(0, Action::Right, 79.0f);
    table.set(0, Action::Up, -80.0f);
    table.set(0, Action::Down, -80.0f);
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
