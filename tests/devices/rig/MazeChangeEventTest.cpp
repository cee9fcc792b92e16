// A change of the world during a run (issue 29): what differs between two mazes, its events.log
// line read back, and a bad line refused naming the field.
#include "files/MazeChangeEvent.h"

#include "grid/MazeChange.h"

#include <gtest/gtest.h>

using namespace coopdyna;

namespace {

Maze fourByFour() {
    Maze m(4, 4);
    m.setObstacle({1, 1}, true);
    m.setGoal({3, 3});
    return m;
}

} // namespace

TEST(MazeChange, NamesTheCellsThatChangedAndRefusesWhatARunCannotTake) {
    const Maze before = fourByFour();
    Maze after = before;
    after.setObstacle({1, 1}, false);
    after.setObstacle({2, 3}, true);
    after.setObstacle({0, 2}, true);
    after.setGoal({3, 0});
    const std::optional<MazeChange> c = mazeChange(before, after);
    ASSERT_TRUE(c);
    EXPECT_EQ(c->blocked, (std::vector<Cell>{{0, 2}, {2, 3}})); // row-major
    EXPECT_EQ(c->freed, (std::vector<Cell>{{1, 1}}));
    EXPECT_EQ(c->goal, (Cell{3, 0}));
    EXPECT_TRUE(changedMaze(before, *c) == after);
    EXPECT_TRUE(mazeChange(before, before)->empty());
    Maze resized(4, 5);
    EXPECT_EQ(mazeChange(before, resized), std::nullopt);
    Maze homed = before;
    homed.setMarkedHome(1, Cell{0, 0});
    EXPECT_EQ(mazeChange(before, homed), std::nullopt);
    Maze side = before;
    side.setCellSide(0.5);
    EXPECT_EQ(mazeChange(before, side), std::nullopt);
}

TEST(MazeChange, CellsAreOneWordThatReadsBack) {
    const std::vector<Cell> cells{{0, 2}, {12, 30}};
    EXPECT_EQ(cellsWord(cells), "0,2;12,30");
    EXPECT_EQ(cellsFromWord("0,2;12,30"), cells);
    EXPECT_EQ(cellsFromWord("_"), std::vector<Cell>{});
    for (const char* bad : {"0", "0,", "0,2;", "a,b", "-1,2", "0;2", "0,2,3"})
        EXPECT_EQ(cellsFromWord(bad), std::nullopt) << bad;
}

TEST(MazeChangeEvent, TheLineReadsBackAsTheChangeAtItsDecision) {
    MazeChange change;
    change.blocked = {{2, 6}};
    change.freed = {{3, 3}, {4, 4}};
    change.goal = Cell{0, 8};
    const SessionEvent e =
        mazeChangedEvent(change, MazeChangeTiming::BetweenTrials, QStringLiteral("decision"), 42);
    const QString line = formatSessionEvent(e);
    EXPECT_TRUE(line.startsWith("maze-changed decision=42 when=between-trials blocked=2,6 "
                                "freed=3,3;4,4 goal=0,8 | "))
        << line.toStdString();
    EXPECT_TRUE(line.contains("(2, 6) blocked, (3, 3) and (4, 4) freed, the goal moved to (0, 8)"))
        << line.toStdString();
    QString error;
    const std::optional<SessionEvent> parsed = parseSessionEvent(line, &error);
    ASSERT_TRUE(parsed) << error.toStdString();
    const std::optional<RecordedMazeChange> back =
        recordedMazeChange(*parsed, QStringLiteral("decision"), &error);
    ASSERT_TRUE(back) << error.toStdString();
    EXPECT_EQ(back->at, 42);
    EXPECT_EQ(back->change, change);
    // The grid's lines count ticks: a line without the count it is read for is refused.
    EXPECT_FALSE(recordedMazeChange(*parsed, QStringLiteral("tick"), &error));
    EXPECT_TRUE(error.contains("tick=")) << error.toStdString();
}

TEST(MazeChangeEvent, ABadCellListIsRefusedNamingTheField) {
    SessionEvent e =
        mazeChangedEvent(MazeChange{}, MazeChangeTiming::NextDecision, QStringLiteral("tick"), 3);
    for (auto& [k, v] : e.fields)
        if (k == "freed") v = QStringLiteral("3;3");
    QString error;
    EXPECT_FALSE(recordedMazeChange(e, QStringLiteral("tick"), &error));
    EXPECT_TRUE(error.contains("freed=3;3")) << error.toStdString();
    EXPECT_EQ(mazeChangeTimingFromKey("between-trials"), MazeChangeTiming::BetweenTrials);
    EXPECT_EQ(mazeChangeTimingFromKey("later"), std::nullopt);
}
