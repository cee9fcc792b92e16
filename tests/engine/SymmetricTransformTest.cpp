#include "grid/MazeFormat.h"
#include "learning/SymmetricTransform.h"

#include <gtest/gtest.h>

using namespace coopdyna;

namespace {

PolicyTable randomTable(GridShape shape, std::uint64_t seed) {
    PolicyTable t(shape);
    Random rng(seed);
    for (int i = 0; i < shape.cellCount(); ++i)
        for (Action a : kAllActions) t.set(i, a, static_cast<float>(rng.uniform() * 10 - 5));
    return t;
}

} // namespace

TEST(SymmetricTransform, IsItsOwnInverseAwayFromObstacles) {
    const GridShape shape(5, 6);
    WorldModel model(shape, {0, 0});
    model.markObstacle({2, 2});
    model.markObstacle({3, 4});
    const PolicyTable original = randomTable(shape, 11);
    PolicyTable t = original;
    transformPolicy(t, model);
    EXPECT_NE(t, original);
    transformPolicy(t, model);
    for (int i = 0; i < shape.cellCount(); ++i) {
        if (model.knownObstacle(i)) continue;
        for (Action a : kAllActions)
            EXPECT_EQ(t.value(i, a), original.value(i, a)) << "cell " << i << " " << actionName(a);
    }
}

TEST(SymmetricTransform, FollowsThePapersScheme) {
    const GridShape shape(3, 3);
    WorldModel model(shape, {0, 0});
    model.markObstacle({1, 2});
    const PolicyTable w = randomTable(shape, 5);
    PolicyTable t = w;
    transformPolicy(t, model);
    const Cell x{1, 1};
    EXPECT_EQ(t.value(x, Action::Left), w.value(Cell{1, 0}, Action::Right));
    EXPECT_EQ(t.value(x, Action::Up), w.value(Cell{0, 1}, Action::Down));
    EXPECT_EQ(t.value(x, Action::Down), w.value(Cell{2, 1}, Action::Up));
    // Towards a known obstacle and towards the edge: unchanged.
    EXPECT_EQ(t.value(x, Action::Right), w.value(x, Action::Right));
    EXPECT_EQ(t.value(Cell{0, 0}, Action::Up), w.value(Cell{0, 0}, Action::Up));
    // The obstacle cell itself is not transformed.
    for (Action a : kAllActions) EXPECT_EQ(t.value(Cell{1, 2}, a), w.value(Cell{1, 2}, a));
}

TEST(SymmetricTransform, ReproducesFigureOne) {
    // Figure 1: initial state (0,0), goal (3,3). A policy whose arrows lead from (0,0) to (3,3)
    // along the top row and the right column becomes one whose arrows lead back along the same path.
    const GridShape shape(4, 4);
    WorldModel model(shape, {0, 0});
    PolicyTable w(shape);
    const std::vector<std::pair<Cell, Action>> path{
        {{0, 0}, Action::Right}, {{0, 1}, Action::Right}, {{0, 2}, Action::Right},
        {{0, 3}, Action::Down},  {{1, 3}, Action::Down},  {{2, 3}, Action::Down}};
    for (const auto& [c, a] : path) w.set(c, a, 3.0f);
    transformPolicy(w, model);
    EXPECT_EQ(w.arrow(shape.indexOf({3, 3})), Action::Up);
    EXPECT_EQ(w.arrow(shape.indexOf({2, 3})), Action::Up);
    EXPECT_EQ(w.arrow(shape.indexOf({1, 3})), Action::Up);
    EXPECT_EQ(w.arrow(shape.indexOf({0, 3})), Action::Left);
    EXPECT_EQ(w.arrow(shape.indexOf({0, 2})), Action::Left);
    EXPECT_EQ(w.arrow(shape.indexOf({0, 1})), Action::Left);
    EXPECT_FALSE(w.arrow(shape.indexOf({0, 0}))); // home: nothing points out of it any more
    EXPECT_FALSE(w.arrow(shape.indexOf({2, 1})));
}
