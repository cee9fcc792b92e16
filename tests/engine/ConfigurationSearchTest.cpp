// LaCAM, the yield rule's complete fallback (engine/team/ConfigurationSearch.h): queues in dead-end
// corridors reordered through a far junction, determinism, the node limit, and the perfect maze
// whose long corridor of homes capped legs before (docs/team-rules.md, "Known limits").
#include "team/ConfigurationSearch.h"

#include "TeamTestSupport.h"
#include "experiment/Checkpoint.h"
#include "grid/MazeGenerator.h"
#include "team/JointPathSearch.h"
#include "team/YieldDeadlockRule.h"

#include <gtest/gtest.h>

using namespace coopdyna;
using namespace coopdyna::testing;

namespace {

// A dead-end corridor along row 2, columns 0 to length - 1, whose only junction is a cross at its
// far end (column length - 1, branches of two cells up and down); one more cell to the right.
Maze deadEndCorridor(int length) {
    std::vector<std::string> rows(5, std::string(length + 1, '#'));
    for (char& c : rows[2])
        c = '.';
    for (int r : {0, 1, 3, 4})
        rows[r][length - 1] = '.';
    rows[2][0] = 'S';
    rows[2][length] = 'G';
    std::string text;
    for (const std::string& r : rows)
        text += r + "\n";
    return mazeText(text);
}

std::vector<std::uint8_t> freeCells(const Maze& m) {
    std::vector<std::uint8_t> free(m.shape().cellCount(), 0);
    for (int c = 0; c < m.shape().cellCount(); ++c)
        free[c] = m.isFree(m.shape().cellAt(c));
    return free;
}

ConfigurationRobot robotAt(const Maze& m, Cell start, std::optional<Cell> target, bool mustReach) {
    ConfigurationRobot r;
    r.start = start;
    r.passable = freeCells(m);
    r.target = target;
    r.mustReach = mustReach;
    return r;
}

// Each step moves each robot by at most one cell into a passable cell; never two in one cell,
// never a swap, never a closed ring.
void expectLegal(const ConfigurationProblem& p, const std::vector<std::vector<Cell>>& steps) {
    std::vector<Cell> at;
    for (const ConfigurationRobot& r : p.robots)
        at.push_back(r.start);
    for (const std::vector<Cell>& next : steps) {
        ASSERT_EQ(next.size(), at.size());
        for (std::size_t i = 0; i < at.size(); ++i) {
            EXPECT_LE(std::abs(next[i].row - at[i].row) + std::abs(next[i].col - at[i].col), 1);
            EXPECT_TRUE(p.robots[i].passable[p.shape.indexOf(next[i])]);
            for (const Cell f : p.fixed)
                EXPECT_NE(next[i], f);
            for (std::size_t j = i + 1; j < at.size(); ++j) {
                EXPECT_NE(next[i], next[j]);
                EXPECT_FALSE(next[i] == at[j] && next[j] == at[i]);
            }
        }
        for (std::size_t i = 0; i < at.size(); ++i) { // follow i's chain of followed cells
            std::size_t x = i;
            for (std::size_t hops = 0; hops <= at.size(); ++hops) {
                if (next[x] == at[x]) break;
                std::size_t ahead = at.size();
                for (std::size_t j = 0; j < at.size(); ++j)
                    if (at[j] == next[x]) ahead = j;
                if (ahead == at.size()) break;
                EXPECT_NE(ahead, i) << "a ring of robots through robot " << i;
                if (ahead == i) break;
                x = ahead;
            }
        }
        at = next;
    }
}

// The perfect maze's jam in miniature: robot 0 comes back into the corridor for its home (2,1),
// deeper than the three robots standing in the corridor's last cells, who want out. They must all
// back out to the junction `length - 1` cells away, robot 0 first, and come past it there.
ConfigurationProblem queueInADeadEnd(const Maze& m, int length) {
    ConfigurationProblem p;
    p.shape = m.shape();
    p.robots.push_back(robotAt(m, Cell{2, 3}, Cell{2, 1}, true));
    for (int col = 0; col < 3; ++col)
        p.robots.push_back(robotAt(m, Cell{2, col}, Cell{2, length}, false));
    return p;
}

} // namespace

TEST(ConfigurationSearch, ARobotGetsBehindAQueueThroughAFarJunction) {
    const int length = 20;
    const Maze m = deadEndCorridor(length);
    const ConfigurationProblem p = queueInADeadEnd(m, length);
    const ConfigurationPath path = findConfigurationPath(p);
    ASSERT_TRUE(path.found);
    expectLegal(p, path.steps);
    EXPECT_EQ(path.steps.back()[0], (Cell{2, 1}));
    // Every robot left the corridor's last cells: robot 0 went out to the junction and back.
    int deepestOut = 0;
    for (const auto& step : path.steps)
        deepestOut = std::max(deepestOut, step[0].col);
    EXPECT_GE(deepestOut, length - 4);
    EXPECT_LE(path.expansions, p.nodeLimit);

    // The exact local step (four robots: the 16 cells nearest them, 20,000 states) cannot see the
    // junction, whether every robot must get nearer its target or only robot 0.
    for (const bool othersAnywhere : {false, true}) {
        JointSearchProblem old;
        old.shape = m.shape();
        old.nodeLimit = YieldSettings{}.nodeLimitQuad;
        old.maxCells = YieldSettings{}.maxCellsQuad;
        for (const ConfigurationRobot& r : p.robots) {
            JointSearchRobot jr;
            jr.start = r.start;
            jr.passable = r.passable;
            const bool needed = r.mustReach || !othersAnywhere;
            if (needed) {
                jr.accept.assign(m.shape().cellCount(), 0);
                for (int c = 0; c < m.shape().cellCount(); ++c) {
                    const Cell cell = m.shape().cellAt(c);
                    const int now = std::abs(r.start.col - r.target->col) +
                                    std::abs(r.start.row - r.target->row);
                    jr.accept[c] =
                        r.passable[c] && cell.row == 2 && std::abs(cell.col - r.target->col) < now;
                }
            }
            old.robots.push_back(std::move(jr));
        }
        EXPECT_TRUE(findJointPath(old).empty()) << othersAnywhere;
    }
}

TEST(ConfigurationSearch, InvertsTheOrderOfFourRobotsInADeadEnd) {
    // Every robot must reach its own cell: the order of the four at the dead end reversed, through
    // the junction 19 cells away (the swap operation backs the queue out).
    const Maze m = deadEndCorridor(20);
    ConfigurationProblem p;
    p.shape = m.shape();
    for (int i = 0; i < 4; ++i)
        p.robots.push_back(robotAt(m, Cell{2, i}, Cell{2, 3 - i}, true));
    const ConfigurationPath path = findConfigurationPath(p);
    ASSERT_TRUE(path.found);
    expectLegal(p, path.steps);
    for (int i = 0; i < 4; ++i)
        EXPECT_EQ(path.steps.back()[i], (Cell{2, 3 - i}));

    // The exact local step with the same goal, within its bounds: nothing.
    JointSearchProblem old;
    old.shape = m.shape();
    old.nodeLimit = YieldSettings{}.nodeLimitQuad;
    old.maxCells = YieldSettings{}.maxCellsQuad;
    for (const ConfigurationRobot& r : p.robots) {
        JointSearchRobot jr;
        jr.start = r.start;
        jr.passable = r.passable;
        jr.accept.assign(m.shape().cellCount(), 0);
        jr.accept[m.shape().indexOf(*r.target)] = 1;
        old.robots.push_back(std::move(jr));
    }
    EXPECT_TRUE(findJointPath(old).empty());
}

TEST(ConfigurationSearch, TheSameProblemGivesTheSamePlan) {
    const Maze m = deadEndCorridor(12);
    const ConfigurationProblem p = queueInADeadEnd(m, 12);
    const ConfigurationPath a = findConfigurationPath(p);
    const ConfigurationPath b = findConfigurationPath(p);
    ASSERT_TRUE(a.found);
    EXPECT_EQ(a.steps, b.steps);
    EXPECT_EQ(a.expansions, b.expansions);
    EXPECT_EQ(a.configurations, b.configurations);
}

TEST(ConfigurationSearch, NoPlanWhereThereIsNoneWithinTheNodeLimit) {
    // Two robots in a corridor without a passing place must swap ends: impossible. The small
    // space is exhausted before the limit; a large one (a robot standing at the junction closes
    // the corridor, and the robots can shuffle in 40 cells) stops at the limit.
    const Maze small = mazeText("S.....G\n");
    ConfigurationProblem p;
    p.shape = small.shape();
    p.robots = {robotAt(small, Cell{0, 1}, Cell{0, 5}, true),
                robotAt(small, Cell{0, 5}, Cell{0, 1}, true)};
    const ConfigurationPath none = findConfigurationPath(p);
    EXPECT_FALSE(none.found);
    EXPECT_TRUE(none.steps.empty());
    EXPECT_LT(none.expansions, p.nodeLimit);

    const Maze m = deadEndCorridor(40);
    ConfigurationProblem q;
    q.shape = m.shape();
    q.nodeLimit = 5000;
    q.fixed = {Cell{2, 39}};
    q.robots = {robotAt(m, Cell{2, 10}, Cell{2, 30}, true),
                robotAt(m, Cell{2, 11}, Cell{2, 9}, true),
                robotAt(m, Cell{2, 20}, Cell{2, 5}, false)};
    const ConfigurationPath limited = findConfigurationPath(q);
    EXPECT_FALSE(limited.found);
    EXPECT_EQ(limited.expansions, q.nodeLimit);
}

TEST(ConfigurationSearch, AStartThatIsAGoalNeedsNoStep) {
    const Maze m = mazeText("S...G\n");
    ConfigurationProblem p;
    p.shape = m.shape();
    p.robots = {robotAt(m, Cell{0, 2}, Cell{0, 2}, true), robotAt(m, Cell{0, 3}, {}, false)};
    const ConfigurationPath path = findConfigurationPath(p);
    EXPECT_TRUE(path.found);
    EXPECT_TRUE(path.steps.empty());
}

namespace {

// The perfect 15x15 maze of seed 1: its four homes are the last cells of a 30-cell corridor with no
// junction (docs/team-rules.md, "Known limits").
int cappedLegsOnThePerfectMaze(int robots, int runs, long& completePlans) {
    MazeGeneratorSettings g;
    g.kind = MazeKind::Perfect;
    g.rows = 15;
    g.cols = 15;
    g.seed = 1;
    const Maze maze = generateMaze(g);
    ExperimentConfig c;
    applyRulesPreset(RulesPreset::Project, c); // the defaults of coopdyna-cli experiment
    c.robots = robots;
    c.trials = 10;
    c.maxSteps = 10000;
    int capped = 0;
    for (int run = 1; run <= runs; ++run) {
        GridExecutor ex(maze, c, run);
        ex.onLegEnded = [&](const LegRecord& l) { capped += l.capped; };
        ex.runToEnd();
        completePlans +=
            dynamic_cast<const YieldDeadlockRule&>(ex.deadlockResolver()).completePlans();
    }
    return capped;
}

} // namespace

TEST(ConfigurationSearch, NoCappedLegOnThePerfectMazeWithALongCorridorOfHomes) {
    for (const int robots : {3, 4}) {
        long completePlans = 0;
        EXPECT_EQ(cappedLegsOnThePerfectMaze(robots, 3, completePlans), 0) << robots << " robots";
        EXPECT_GT(completePlans, 0) << robots << " robots"; // the fallback was needed
    }
}

TEST(ConfigurationSearch, ACompletePlanComesBackFromACheckpoint) {
    MazeGeneratorSettings g;
    g.kind = MazeKind::Perfect;
    g.rows = 15;
    g.cols = 15;
    g.seed = 1;
    const Maze maze = generateMaze(g);
    ExperimentConfig c;
    applyRulesPreset(RulesPreset::Project, c);
    c.robots = 4;
    c.trials = 10;
    c.maxSteps = 10000;
    GridExecutor ex(maze, c, 1);
    const auto& rule = dynamic_cast<const YieldDeadlockRule&>(ex.deadlockResolver());
    auto playingComplete = [&] {
        const auto s = rule.state(4);
        return s.plan && s.plan->complete && s.plan->next > 0;
    };
    while (!playingComplete() && !ex.finished())
        ex.tick();
    ASSERT_TRUE(playingComplete());
    const std::string saved = writeCheckpoint(ex);
    EXPECT_NE(saved.find(" complete\n"), std::string::npos);
    GridExecutor restored(maze, c, 1);
    restoreCheckpoint(restored, saved, "saved");
    const auto& back = dynamic_cast<const YieldDeadlockRule&>(restored.deadlockResolver());
    EXPECT_EQ(back.state(4), rule.state(4));
    EXPECT_EQ(writeCheckpoint(restored), saved);
}
