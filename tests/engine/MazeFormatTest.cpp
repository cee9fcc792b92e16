#include "grid/MazeFormat.h"

#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace coopdyna;

namespace {

std::string readFile(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// The error text for `text`, or "" if it parses.
std::string errorOf(const std::string& text) {
    try {
        parseMaze(text, "m.maze");
    } catch (const MazeFormatError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(MazeFormat, ParsesTheDynaMaze) {
    const Maze m = parseMaze(readFile(COOPDYNA_MAZE_DIR "/dyna-maze.maze"), "dyna-maze.maze");
    EXPECT_EQ(m.rows(), 6);
    EXPECT_EQ(m.cols(), 9);
    EXPECT_EQ(m.goal(), (Cell{0, 8}));
    EXPECT_EQ(m.markedHome(1), (Cell{2, 0}));
    EXPECT_TRUE(m.isObstacle({1, 2}));
    EXPECT_FALSE(m.isObstacle({0, 0}));
    EXPECT_DOUBLE_EQ(m.cellSide(), 0.25);
    EXPECT_EQ(shortestPathLength(m, {2, 0}, m.goal()), 14);
}

TEST(MazeFormat, ShippedMazesParseAndRoundTrip) {
    for (const char* name : {"dyna-maze.maze", "figure1-4x4.maze", "paper-two-robots.maze"}) {
        const Maze m = parseMaze(readFile(std::string(COOPDYNA_MAZE_DIR "/") + name), name);
        EXPECT_EQ(parseMaze(formatMaze(m), "again"), m) << name;
        EXPECT_EQ(robotHomes(m, 2).size(), 2u) << name;
    }
}

TEST(MazeFormat, MetadataAndComments) {
    const Maze m = parseMaze("; name: tiny\n; a comment\n; cell: 0.5\n\nS.G\n", "t");
    EXPECT_EQ(m.name(), "tiny");
    EXPECT_DOUBLE_EQ(m.cellSide(), 0.5);
    EXPECT_EQ(m.rows(), 1);
    EXPECT_EQ(parseMaze("S.G   \r\n", "t").cols(), 3); // trailing spaces and CR are ignored
}

TEST(MazeFormat, ErrorsNameLineAndColumn) {
    EXPECT_EQ(errorOf("S.G\n.x.\n"),
              "m.maze:2:2: unexpected character 'x' (cells are . # G S or 2-9)");
    EXPECT_EQ(errorOf("; c\nS.G\n..\n"), "m.maze:3:3: row has 2 cells, expected 3 like line 2");
    EXPECT_EQ(errorOf("S.G\n..G\n"), "m.maze:2:3: second goal 'G' (the first is at 1:3)");
    EXPECT_EQ(errorOf("S..\n...\n"), "m.maze:2:1: no goal 'G' in the maze");
    EXPECT_EQ(errorOf("..G\n"), "m.maze:1:1: no home 'S' of robot 1 in the maze");
    EXPECT_EQ(errorOf("S#G\n"), "m.maze:1:1: home of robot 1 cannot reach the goal");
    EXPECT_EQ(errorOf("S.G\n#2#\n.##\n3..\n"), "m.maze:4:1: home of robot 3 cannot reach the goal");
    EXPECT_EQ(errorOf("S.G2\n2...\n"), "m.maze:2:1: second home of robot 2 (the first is at 1:4)");
    EXPECT_EQ(errorOf("; cell: -1\nS.G\n"),
              "m.maze:1:9: cell side must be a positive number of metres, got '-1'");
    EXPECT_EQ(errorOf("; cell: abc\nS.G\n"),
              "m.maze:1:9: cell side must be a positive number of metres, got 'abc'");
    EXPECT_EQ(errorOf("; only comments\n"), "m.maze:1:1: no grid rows");
    EXPECT_EQ(errorOf(""), "m.maze:1:1: no grid rows");
    EXPECT_EQ(errorOf("S" + std::string(1000, '.') + "G\n"),
              "m.maze:1:1001: more than 1000 columns");
    std::string tall = "S\nG\n";
    for (int i = 0; i < 999; ++i)
        tall += ".\n";
    EXPECT_EQ(errorOf(tall), "m.maze:1001:1: more than 1000 rows");
}

TEST(MazeFormat, HomesOfUnmarkedRobotsAreNearestToS) {
    // S at (1,1); breadth-first then row-major: (0,1) (1,0) (1,2) (2,1) at distance 1.
    const Maze m = parseMaze("...\n.S.\n..G\n", "t");
    const std::vector<Cell> homes = robotHomes(m, 4);
    ASSERT_EQ(homes.size(), 4u);
    EXPECT_EQ(homes[0], (Cell{1, 1}));
    EXPECT_EQ(homes[1], (Cell{0, 1}));
    EXPECT_EQ(homes[2], (Cell{1, 0}));
    EXPECT_EQ(homes[3], (Cell{1, 2}));
    // A marked home is kept and never reused.
    const Maze marked = parseMaze("...\n.S3\n..G\n", "t");
    const std::vector<Cell> h = robotHomes(marked, 3);
    EXPECT_EQ(h[2], (Cell{1, 2}));
    EXPECT_EQ(h[1], (Cell{0, 1}));
    // Never on the goal; no room gives nothing.
    EXPECT_TRUE(robotHomes(parseMaze("SG\n", "t"), 2).empty());
}
