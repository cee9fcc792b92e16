#include "grid/MovingAiMap.h"

#include "grid/MazeFormat.h"

#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace coopdyna;

namespace {

std::string readMapFile(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string header(int height, int width) {
    return "type octile\nheight " + std::to_string(height) + "\nwidth " + std::to_string(width) +
           "\nmap\n";
}

// The error text for `text`, or "" if it parses.
std::string mapErrorOf(const std::string& text, const MapEndpoints& endpoints = {}) {
    try {
        parseMovingAiMap(text, "m.map", "m", endpoints);
    } catch (const MapFormatError& e) {
        return e.what();
    }
    return "";
}

int freeCells(const Maze& m) {
    int n = 0;
    for (int r = 0; r < m.rows(); ++r)
        for (int c = 0; c < m.cols(); ++c)
            n += m.isFree({r, c}) ? 1 : 0;
    return n;
}

} // namespace

TEST(MovingAiMap, TheShippedRandomMapHasTheIssuesShortestPath) {
    const Maze m = parseMovingAiMap(readMapFile(COOPDYNA_MAZE_DIR "/movingai/random-32-32-10.map"),
                                    "random-32-32-10.map", "random-32-32-10");
    EXPECT_EQ(m.rows(), 32);
    EXPECT_EQ(m.cols(), 32);
    EXPECT_EQ(m.markedHome(1), (Cell{0, 0})); // its top-left cell is free
    EXPECT_EQ(shortestPathLength(m, {0, 0}, m.goal()), 62);
    // No kept cell is farther from home than the goal.
    for (int r = 0; r < 32; ++r)
        for (int c = 0; c < 32; ++c)
            if (auto d = shortestPathLength(m, {0, 0}, {r, c})) {
                EXPECT_LE(*d, 62);
            }
    EXPECT_EQ(m.name(), "random-32-32-10");
    // It round-trips through the .maze format.
    EXPECT_EQ(parseMaze(formatMaze(m), "again"), m);
}

TEST(MovingAiMap, RingAndEmptyMaps) {
    const Maze ring =
        parseMovingAiMap(readMapFile(COOPDYNA_MAZE_DIR "/movingai/loop.map"), "loop.map", "loop");
    EXPECT_EQ(ring.markedHome(1), (Cell{0, 0}));
    EXPECT_EQ(ring.goal(), (Cell{3, 3}));
    EXPECT_TRUE(ring.isObstacle({1, 1}));
    EXPECT_EQ(freeCells(ring), 12);
    const Maze empty = parseMovingAiMap(readMapFile(COOPDYNA_MAZE_DIR "/movingai/empty-8-8.map"),
                                        "empty-8-8.map", "empty");
    EXPECT_EQ(empty.markedHome(1), (Cell{0, 0}));
    EXPECT_EQ(empty.goal(), (Cell{7, 7}));
    EXPECT_EQ(freeCells(empty), 64);
}

TEST(MovingAiMap, OnlyTheLargestRegionIsKept) {
    // Left: a region of 4 cells; right: a region of 8 (G is a plain free cell).
    const Maze m = parseMovingAiMap(header(3, 6) + "..@G..\n..@...\n@@@@..\n", "m.map", "m");
    EXPECT_EQ(freeCells(m), 8);
    EXPECT_TRUE(m.isObstacle({0, 0}));
    EXPECT_TRUE(m.isObstacle({1, 1}));
    EXPECT_EQ(m.markedHome(1), (Cell{0, 3})); // smallest row+column of the kept region
    EXPECT_EQ(m.goal(), (Cell{2, 5}));
}

TEST(MovingAiMap, TiesFollowTheRules) {
    // Home: (0,1) and (1,0) have the same sum; the smaller row wins.
    Maze m = parseMovingAiMap(header(2, 2) + "@.\n..\n", "m.map", "m");
    EXPECT_EQ(m.markedHome(1), (Cell{0, 1}));
    EXPECT_EQ(m.goal(), (Cell{1, 0})); // distance 2, the only one
    // Goal: (0,2) and (2,0) are both 2 from (0,0); the larger row wins. (2,2) is cut off.
    m = parseMovingAiMap(header(3, 3) + "...\n.@@\n.@.\n", "m.map", "m");
    EXPECT_EQ(m.goal(), (Cell{2, 0}));
    EXPECT_TRUE(m.isObstacle({2, 2}));
    // Same row: the larger column wins.
    m = parseMovingAiMap(header(2, 3) + "...\n...\n", "m.map", "m", {Cell{1, 1}, std::nullopt});
    EXPECT_EQ(m.markedHome(1), (Cell{1, 1}));
    EXPECT_EQ(m.goal(), (Cell{0, 2})); // (0,0) and (0,2) at 2: row 0 both, larger column
}

TEST(MovingAiMap, GivenEndpointsAreUsedAndChecked) {
    const std::string text = header(3, 4) + "....\n.@@.\nT...\n";
    const Maze m = parseMovingAiMap(text, "m.map", "m", {Cell{2, 3}, Cell{0, 1}});
    EXPECT_EQ(m.markedHome(1), (Cell{2, 3}));
    EXPECT_EQ(m.goal(), (Cell{0, 1}));
    EXPECT_EQ(mapErrorOf(text, {Cell{1, 1}, std::nullopt}),
              "m.map:4: home 1,1 is not a cell of the map's largest free region");
    EXPECT_EQ(mapErrorOf(text, {std::nullopt, Cell{9, 0}}),
              "m.map:4: goal 9,0 is not a cell of the map's largest free region");
    EXPECT_EQ(mapErrorOf(text, {Cell{0, 0}, Cell{0, 0}}),
              "m.map:4: the home and the goal are the same cell 0,0");
}

TEST(MovingAiMap, WindowsLineEndsAndHeaderOrderAreAccepted) {
    const Maze m = parseMovingAiMap("type octile\r\nwidth 3\r\nheight 2\r\nmap\r\n..@\r\n...\r\n\n",
                                    "m.map", "m");
    EXPECT_EQ(m.rows(), 2);
    EXPECT_EQ(m.cols(), 3);
    EXPECT_TRUE(m.isObstacle({0, 2}));
}

TEST(MovingAiMap, BadFilesNameTheLineAndTheProblem) {
    EXPECT_EQ(mapErrorOf(""), "m.map:1: the file ends before the 'type' line");
    EXPECT_EQ(mapErrorOf("kind octile\n"), "m.map:1: expected 'type ...', got 'kind octile'");
    EXPECT_EQ(mapErrorOf("type octile\nheight x\n"),
              "m.map:2: height must be a whole number, got 'x'");
    EXPECT_EQ(mapErrorOf("type octile\nheight 2000\n"),
              "m.map:2: height 2000 is out of range 1..1000");
    EXPECT_EQ(mapErrorOf("type octile\nheight 2\nrows 3\n"),
              "m.map:3: expected 'width N', got 'rows 3'");
    EXPECT_EQ(mapErrorOf("type octile\nheight 2\nwidth 2\nmop\n"),
              "m.map:4: expected 'map', got 'mop'");
    EXPECT_EQ(mapErrorOf(header(2, 3) + "...\n.?.\n"),
              "m.map:6: unexpected character '?' in column 2 (cells are . G S free, @ T O W not)");
    EXPECT_EQ(mapErrorOf(header(2, 3) + "...\n....\n"),
              "m.map:6: row has 4 cells, the header says width 3");
    EXPECT_EQ(mapErrorOf(header(3, 3) + "...\n...\n"),
              "m.map:6: the map has 2 rows, its header says height 3");
    EXPECT_EQ(mapErrorOf(header(1, 3) + "...\n\nmore\n"), "m.map:7: text after the map's 1 rows");
    EXPECT_EQ(mapErrorOf(header(1, 3) + "@@@\n"), "m.map:4: the map has no free cell");
    EXPECT_EQ(mapErrorOf(header(1, 3) + ".@.\n"),
              "m.map:4: the map has no two connected free cells");
    EXPECT_EQ(
        mapErrorOf(header(1, 2) + ".\x01\n"),
        "m.map:5: unexpected character '\\x01' in column 2 (cells are . G S free, @ T O W not)");
}
