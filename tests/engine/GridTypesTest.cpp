#include "grid/GridTypes.h"

#include <gtest/gtest.h>

using namespace coopdyna;

TEST(GridTypes, OppositeUndoesNeighbour) {
    const Cell c{3, 5};
    for (Action a : kAllActions) {
        EXPECT_NE(neighbour(c, a), c);
        EXPECT_EQ(neighbour(neighbour(c, a), opposite(a)), c);
        EXPECT_EQ(opposite(opposite(a)), a);
        EXPECT_EQ(actionBetween(c, neighbour(c, a)), a);
        EXPECT_EQ(actionFromName(actionName(a)), a);
    }
    EXPECT_EQ(neighbour(c, Action::Up), (Cell{2, 5})); // row 0 is drawn at the top
    EXPECT_FALSE(actionBetween(c, Cell{4, 6}));
}

TEST(GridTypes, ShapeIndexRoundTrip) {
    const GridShape s(4, 7);
    for (int i = 0; i < s.cellCount(); ++i)
        EXPECT_EQ(s.indexOf(s.cellAt(i)), i);
    EXPECT_FALSE(s.contains({-1, 0}));
    EXPECT_FALSE(s.contains({0, 7}));
    EXPECT_TRUE(s.contains({3, 6}));
}
