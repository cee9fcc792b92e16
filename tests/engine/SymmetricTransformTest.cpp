#include "learning/SymmetricTransform.h"

#include "grid/MazeFormat.h"

#include <gtest/gtest.h>

using namespace coopdyna;

namespace {

PolicyTable randomTable(GridShape shape, std::uint64_t seed) {
    PolicyTable t(shape);
    Random rng(seed);
    for (int i = 0; i < shape.cellCount(); ++i)
        for (Action a : kAllActions)
            t.set(i, a, static_cast<float>(rng.uniform() * 10 - 5));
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
    for (Action a : kAllActions)
        EXPECT_EQ(t.value(Cell{1, 2}, a), w.value(Cell{1, 2}, a));
}

TEST(SymmetricTransform, ReproducesFigureOne) {
    // Figure 1: initial state (0,0), goal (3,3). A policy whose arrows lead from (0,0) to (3,3)
    // along the top row and the right column becomes one whose arrows lead back along the same
    // path.
    const GridShape shape(4, 4);
    WorldModel model(shape, {0, 0});
    PolicyTable w(shape);
    const std::vector<std::pair<Cell, Action>> path{
        {{0, 0}, Action::Right}, {{0, 1}, Action::Right}, {{0, 2}, Action::Right},
        {{0, 3}, Action::Down},  {{1, 3}, Action::Down},  {{2, 3}, Action::Down}};
    for (const auto& [c, a] : path)
        w.set(c, a, 3.0f);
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

namespace {

// A map that knows every cell of `text` ('#' obstacle, '?' unknown, anything else free).
WorldModel knownMap(const std::vector<std::string>& text, Cell home) {
    const GridShape shape(static_cast<int>(text.size()), static_cast<int>(text[0].size()));
    WorldModel m(shape, home);
    for (int r = 0; r < shape.rows(); ++r)
        for (int c = 0; c < shape.cols(); ++c) {
            if (text[r][c] == '#')
                m.markObstacle({r, c});
            else if (text[r][c] != '?')
                m.markFree({r, c});
        }
    return m;
}

std::string flags(const std::vector<char>& f, GridShape shape) {
    std::string out;
    for (int i = 0; i < shape.cellCount(); ++i) {
        out += f[i] ? 'D' : '.';
        if (i % shape.cols() == shape.cols() - 1) out += '/';
    }
    return out;
}

} // namespace

TEST(DeadEnds, PocketsAndRegionsHangingOffTheWayAtOneCell) {
    // Home (0,0), goal (0,6). A pocket below (0,2); a loop hanging off (0,4) below it.
    const std::vector<std::string> text{
        "S.....G", "##.#.##", "##.#...", "####.#.", "####...",
    };
    const WorldModel m = knownMap(text, {0, 0});
    EXPECT_EQ(flags(knownDeadEnds(m, {0, 0}, {0, 6}), m.shape()), "......./"
                                                                  "..D.D../"
                                                                  "..D.DDD/"
                                                                  "....D.D/"
                                                                  "....DDD/");
}

TEST(DeadEnds, AWayRoundIsNoDeadEndAndUnknownCellsKeepARegionOpen) {
    // Two ways from home to goal: nothing is a dead end.
    const WorldModel ring = knownMap({"S..G", ".##.", "...."}, {0, 0});
    for (char f : knownDeadEnds(ring, {0, 0}, {0, 3}))
        EXPECT_EQ(f, 0);
    // A branch that may lead round through a cell the robot has not seen: not a dead end; once
    // that cell is known to be an obstacle, the whole branch is one.
    const WorldModel open = knownMap({"S..G", "#.#?", "#..."}, {0, 0});
    const auto f = knownDeadEnds(open, {0, 0}, {0, 3});
    for (Cell c : {Cell{1, 1}, Cell{2, 2}, Cell{2, 3}})
        EXPECT_EQ(f[open.shape().indexOf(c)], 0);
    const WorldModel closed = knownMap({"S..G", "#.##", "#..."}, {0, 0});
    const auto g = knownDeadEnds(closed, {0, 0}, {0, 3});
    for (Cell c : {Cell{1, 1}, Cell{2, 2}, Cell{2, 3}})
        EXPECT_EQ(g[closed.shape().indexOf(c)], 1);
}

TEST(DeadEnds, TheTransformLeavesThemAsTheyAre) {
    const WorldModel m = knownMap({"S..G", "#.##", "####"}, {0, 0});
    const auto dead = knownDeadEnds(m, {0, 0}, {0, 3});
    PolicyTable w(m.shape());
    w.set(Cell{1, 1}, Action::Up, 5.0f);    // the way out of the pocket, learned going forward
    w.set(Cell{0, 1}, Action::Down, -2.0f); // going in was a mistake
    w.set(Cell{0, 1}, Action::Right, 3.0f);
    PolicyTable literal = w, kept = w;
    transformPolicy(literal, m);
    transformPolicy(kept, m, dead);
    // The paper's scheme sends the robot into the pocket on its way back ...
    EXPECT_EQ(literal.value(Cell{0, 1}, Action::Down), 5.0f);
    // ... leaving the pocket alone keeps "out" and "don't go in" in both directions.
    EXPECT_EQ(kept.value(Cell{0, 1}, Action::Down), -2.0f);
    EXPECT_EQ(kept.value(Cell{1, 1}, Action::Up), 5.0f);
    // Elsewhere it is the paper's scheme.
    EXPECT_EQ(kept.value(Cell{0, 2}, Action::Left), 3.0f);
    EXPECT_EQ(kept.value(Cell{0, 2}, Action::Left), literal.value(Cell{0, 2}, Action::Left));
}
