#include "grid/MazeGenerator.h"

#include "grid/MazeFormat.h"

#include <gtest/gtest.h>

using namespace coopdyna;

TEST(MazeGenerator, EveryKindSatisfiesTheFormatsRules) {
    for (MazeKind kind : {MazeKind::Random, MazeKind::Perfect, MazeKind::Rooms})
        for (int size : {2, 3, 7, 16, 41})
            for (std::uint64_t seed = 1; seed <= 8; ++seed) {
                MazeGeneratorSettings s;
                s.kind = kind;
                s.rows = size;
                s.cols = size + 3;
                s.seed = seed;
                s.density = 0.4;
                const Maze m = generateMaze(s);
                // The canonical text parses again (parseMaze checks every rule, homes reach G).
                const Maze again = parseMaze(formatMaze(m), "generated");
                EXPECT_EQ(again, m) << mazeKindName(kind) << " " << size << " seed " << seed;
                EXPECT_TRUE(shortestPathLength(m, *m.markedHome(1), m.goal()));
                EXPECT_FALSE(m.isObstacle(m.goal()));
            }
}

TEST(MazeGenerator, SameSeedSameMaze) {
    MazeGeneratorSettings s;
    s.rows = 30;
    s.cols = 30;
    s.seed = 4;
    EXPECT_EQ(generateMaze(s), generateMaze(s));
    MazeGeneratorSettings t = s;
    t.seed = 5;
    EXPECT_NE(generateMaze(s), generateMaze(t));
}

TEST(MazeGenerator, RandomDensityIsRoughlyTheRequestedOne) {
    MazeGeneratorSettings s;
    s.rows = 100;
    s.cols = 100;
    s.density = 0.2;
    const Maze m = generateMaze(s);
    int obstacles = 0;
    for (int r = 0; r < m.rows(); ++r)
        for (int c = 0; c < m.cols(); ++c)
            obstacles += m.isObstacle({r, c});
    // Unreachable pockets become obstacles too, so a little above the density.
    EXPECT_GT(obstacles, 1900);
    EXPECT_LT(obstacles, 2600);
}

TEST(MazeGenerator, PerfectMazeIsATree) {
    // In a perfect maze the free cells form a tree: edges = cells - 1.
    MazeGeneratorSettings s;
    s.kind = MazeKind::Perfect;
    s.rows = 21;
    s.cols = 31;
    const Maze m = generateMaze(s);
    int cells = 0, edges = 0;
    for (int r = 0; r < m.rows(); ++r)
        for (int c = 0; c < m.cols(); ++c) {
            if (m.isObstacle({r, c})) continue;
            ++cells;
            edges += m.isFree({r, c + 1}) + m.isFree({r + 1, c});
        }
    EXPECT_EQ(edges, cells - 1);
}

TEST(MazeGenerator, RefusesWhatCannotBeBuilt) {
    MazeGeneratorSettings s;
    s.rows = 2;
    s.cols = 2;
    s.robots = 4; // 4 cells, one of them the goal
    EXPECT_THROW(generateMaze(s), std::invalid_argument);
    s.robots = 1;
    s.density = 2;
    EXPECT_TRUE(validate(s));
    EXPECT_THROW(generateMaze(s), std::invalid_argument);
}
