// Tests of `coopdyna-cli figure`: the data behind Figure 1 (the transformation's involution, the
// arrows drawn where the tables say), the study's averaging, and the PNGs the real command writes.
#include "cli/FigureCommand.h"

#include "cli/AblationFigure.h"
#include "cli/CliSupport.h"
#include "cli/CurvesFigure.h"
#include "cli/PlotCharts.h"
#include "cli/StudyFigures.h"
#include "files/MazeFile.h"
#include "learning/SymmetricTransform.h"
#include "support/CliProcess.h"

#include <QApplication>
#include <QFile>
#include <QImage>
#include <QProcess>
#include <QTemporaryDir>
#include <cmath>
#include <gtest/gtest.h>
#include <set>

using namespace coopdyna;

namespace {

using Result = coopdyna::testing::CliResult;
using coopdyna::testing::runCli;

Maze loadMaze(const char* name) {
    const MazeLoad load = loadMazeFile(QString(COOPDYNA_MAZE_DIR "/") + name);
    if (!load.maze) throw std::runtime_error(load.error);
    return *load.maze;
}

bool dark(QRgb c) {
    return qRed(c) < 90 && qGreen(c) < 90 && qBlue(c) < 100;
}

// Any dark (arrow-coloured) pixel within `radius` of p.
bool darkNear(const QImage& image, QPointF p, int radius = 2) {
    for (int dy = -radius; dy <= radius; ++dy)
        for (int dx = -radius; dx <= radius; ++dx) {
            const QPoint q(static_cast<int>(p.x()) + dx, static_cast<int>(p.y()) + dy);
            if (image.rect().contains(q) && dark(image.pixel(q))) return true;
        }
    return false;
}

QPointF direction(Action a) {
    switch (a) {
    case Action::Left:
        return {-1, 0};
    case Action::Right:
        return {1, 0};
    case Action::Up:
        return {0, -1};
    case Action::Down:
        return {0, 1};
    }
    return {};
}

// Checks every free cell but the goal and the home (their labels are drawn there): an arrow where
// the table's largest value is positive, pointing its way; none where all values are <= 0.
// Returns the number of arrows seen.
int checkArrows(const Maze& maze, const PolicyTable& policy) {
    QTransform t;
    const QImage image = cli::renderPolicyPanel(maze, policy, QSize(440, 440), &t);
    const double side = t.m11() * maze.cellSide();
    const Cell home = robotHomes(maze, 1).front();
    int arrows = 0;
    for (int i = 0; i < maze.shape().cellCount(); ++i) {
        const Cell c = maze.shape().cellAt(i);
        if (maze.isObstacle(c) || c == maze.goal() || c == home) continue;
        const QPointF centre =
            t.map(QPointF((c.col + 0.5) * maze.cellSide(), (c.row + 0.5) * maze.cellSide()));
        const std::optional<Action> a = policy.arrow(i);
        SCOPED_TRACE("cell (" + std::to_string(c.row) + "," + std::to_string(c.col) + ")");
        if (!a) {
            EXPECT_FALSE(darkNear(image, centre, 4));
            continue;
        }
        ++arrows;
        const QPointF d = direction(*a), n(-d.y(), d.x());
        EXPECT_TRUE(darkNear(image, centre + d * (0.2 * side)));  // the shaft
        EXPECT_FALSE(darkNear(image, centre + n * (0.2 * side))); // nothing across it
        EXPECT_FALSE(darkNear(image, centre - n * (0.2 * side)));
        EXPECT_TRUE(
            darkNear(image, centre + (d * 0.23 + n * 0.055) * side)); // the head at the front
        EXPECT_FALSE(
            darkNear(image, centre + (-d * 0.23 + n * 0.055) * side)); // and not at the back
    }
    return arrows;
}

// Distinct colours in the image: a blank or single-colour picture has one or two.
int colours(const QImage& image) {
    std::set<QRgb> seen;
    for (int y = 0; y < image.height(); y += 3)
        for (int x = 0; x < image.width(); x += 3)
            seen.insert(image.pixel(x, y));
    return static_cast<int>(seen.size());
}

bool hasColourNear(const QImage& image, QColor colour, int tolerance = 30) {
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            const QColor c = image.pixelColor(x, y);
            if (std::abs(c.red() - colour.red()) + std::abs(c.green() - colour.green()) +
                    std::abs(c.blue() - colour.blue()) <
                tolerance)
                return true;
        }
    return false;
}

} // namespace

TEST(FigureOneData, BeforeIsTheAgentsTableTransformedBackAndTheTransformIsAnInvolution) {
    const Maze maze = loadMaze("figure1-4x4.maze");
    const cli::FirstGoalEntry entry = cli::firstGoalEntry(maze, cli::figure1Config(1), 1);
    EXPECT_EQ(entry.agent.position(), maze.goal());
    EXPECT_EQ(entry.agent.leg(), Leg::Back); // it has turned round
    PolicyTable again = entry.goalDirected;
    transformPolicy(again, entry.agent.model(), entry.deadEnds);
    EXPECT_EQ(again, entry.agent.policy()); // transforming "before" gives "after"
    transformPolicy(again, entry.agent.model(), entry.deadEnds);
    EXPECT_EQ(again, entry.goalDirected); // and once more gives "before" back
    EXPECT_FALSE(entry.goalDirected == entry.agent.policy());
}

TEST(FigureOneData, SameSeedSameTablesOtherSeedOtherRun) {
    const Maze maze = loadMaze("figure1-4x4.maze");
    const auto a = cli::firstGoalEntry(maze, cli::figure1Config(7), 1);
    const auto b = cli::firstGoalEntry(maze, cli::figure1Config(7), 1);
    EXPECT_EQ(a.goalDirected, b.goalDirected);
    EXPECT_EQ(a.ticks, b.ticks);
    bool differs = false;
    for (std::uint64_t seed = 8; seed < 12 && !differs; ++seed)
        differs = !(cli::firstGoalEntry(maze, cli::figure1Config(seed), 1).goalDirected ==
                    a.goalDirected);
    EXPECT_TRUE(differs);
}

TEST(FigureOnePanel, ArrowsPointWhereTheTablesSayBeforeAndAfter) {
    const Maze maze = loadMaze("figure1-4x4.maze");
    const cli::FirstGoalEntry entry = cli::firstGoalEntry(maze, cli::figure1Config(1), 1);
    EXPECT_GT(checkArrows(maze, entry.goalDirected), 0);
    EXPECT_GT(checkArrows(maze, entry.agent.policy()), 0);
}

TEST(FigureOnePanel, NoArrowWhereAllValuesAreZeroOrNegative) {
    const Maze maze = loadMaze("figure1-4x4.maze");
    PolicyTable policy(maze.shape());
    policy.set(Cell{0, 2}, Action::Down, 0.5f);   // positive: an arrow down
    policy.set(Cell{2, 0}, Action::Right, -0.5f); // negative only: none
    policy.set(Cell{1, 2}, Action::Left, 0.3f);
    policy.set(Cell{1, 2}, Action::Up, 0.9f); // the largest wins: up
    EXPECT_EQ(checkArrows(maze, policy), 2);
}

TEST(StudyData, MeansOverRunsRobotsAndLegsAndFirstTrips) {
    QTemporaryDir dir;
    const QString csv = dir.filePath("sweep.csv");
    QFile f(csv);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    const QByteArray prefix = "0,m,10,10,cooperative,dyna-pi,";
    const QByteArray rest = ",5,100,4,0.1,0.97,0.01,0,0,yield,1,";
    f.write("job,maze,rows,cols,mode,planner,robots,trials,planning_steps,alpha,beta,gamma,step_"
            "cost,loss,noise,"
            "deadlock,seed,run,robot,trial,leg,steps,deadlocks\n");
    // 1 robot, 2 runs: first trips 100 and 60, back legs 40 and 20.
    f.write(prefix + "1" + rest + "1,1,1,forward,100,0\n" + prefix + "1" + rest +
            "1,1,1,back,40,0\n");
    f.write(prefix + "1" + rest + "2,1,1,forward,60,0\n" + prefix + "1" + rest +
            "2,1,1,back,20,0\n");
    // 2 robots, 1 run: first trips 30 and 50, deadlocks 1+3 and 0+2.
    f.write(prefix + "2" + rest + "1,1,1,forward,30,1\n" + prefix + "2" + rest +
            "1,1,1,back,10,3\n");
    f.write(prefix + "2" + rest + "1,2,1,forward,50,0\n" + prefix + "2" + rest +
            "1,2,1,back,30,2\n");
    f.close();
    const std::vector<cli::StudyGroup> groups = cli::readStudy({csv});
    ASSERT_EQ(groups.size(), 2u);
    EXPECT_EQ(groups[0].robots, 1);
    EXPECT_EQ(groups[0].runs, 2);
    EXPECT_DOUBLE_EQ(groups[0].firstTrip, 80);
    EXPECT_DOUBLE_EQ(groups[0].stepsPerTrial.at(0), (100 + 40 + 60 + 20) / 4.0);
    EXPECT_DOUBLE_EQ(groups[1].firstTrip, 40);
    EXPECT_DOUBLE_EQ(groups[1].teamFirstTrip, 30);
    EXPECT_DOUBLE_EQ(groups[1].deadlocksPerTrial.at(0), (4 + 2) / 2.0);

    const QStringList written = cli::renderStudyFigures({csv}, dir.filePath("out"), "s-");
    EXPECT_TRUE(written.contains(dir.filePath("out/s-speedup.png")));
    EXPECT_FALSE(written.contains(dir.filePath("out/s-loss.png"))); // the data do not vary the loss
    const QImage speed(dir.filePath("out/s-speedup.png"));
    EXPECT_EQ(speed.size(), QSize(1280, 480));
    EXPECT_TRUE(hasColourNear(speed, cli::seriesColour(0)));
}

// The ablation's numbers (docs/paper-fidelity.md): first trip and trial 5 per run (mean over the
// robots), their mean and 95 % t-interval over runs, capped legs = legs at max_steps.
TEST(AblationData, MeansIntervalsAndCappedLegs) {
    QTemporaryDir dir;
    const QString csv = dir.filePath("ablation.csv");
    QFile f(csv);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write("job,variant,max_steps,run,robot,trial,leg,steps\n"
            "0,arena / paper,300,1,1,1,forward,100\n"
            "0,arena / paper,300,1,1,5,forward,10\n"
            "0,arena / paper,300,1,1,5,back,20\n"
            "1,arena / paper,300,2,1,1,forward,200\n"
            "1,arena / paper,300,2,1,5,forward,30\n"
            "1,arena / paper,300,2,1,5,back,10\n"
            "2,arena / paper,300,3,1,1,forward,300\n" // capped: the run ends
            "3,arena / project,300,1,1,1,forward,50\n"
            "4,other / project,300,1,1,1,forward,40\n"
            "4,other / project,300,1,2,1,forward,60\n");
    f.close();
    const std::vector<cli::AblationCell> cells = cli::readAblation({csv});
    ASSERT_EQ(cells.size(), 3u);
    EXPECT_EQ(cells[0].arena, "arena");
    EXPECT_EQ(cells[0].variant, "paper");
    EXPECT_DOUBLE_EQ(cells[0].firstTrip.mean, 200);
    EXPECT_EQ(cells[0].firstTrip.runs, 3);
    EXPECT_NEAR(cells[0].firstTrip.half, 4.303 * 100 / std::sqrt(3.0), 1e-9); // t(2), sd 100
    EXPECT_DOUBLE_EQ(cells[0].trial5.mean, 17.5); // runs: (10+20)/2 and (30+10)/2
    EXPECT_EQ(cells[0].trial5.runs, 2);
    EXPECT_NEAR(cells[0].trial5.half, 12.706 * std::sqrt(12.5) / std::sqrt(2.0), 1e-9);
    EXPECT_EQ(cells[0].cappedLegs, 1);
    EXPECT_EQ(cells[0].legs, 7);
    EXPECT_EQ(cells[1].variant, "project");
    EXPECT_EQ(cells[1].trial5.runs, 0);
    EXPECT_EQ(cells[2].arena, "other");
    EXPECT_DOUBLE_EQ(cells[2].firstTrip.mean, 50); // one run: the mean of its two robots
    const std::string table = cli::ablationTable(cells);
    EXPECT_NE(table.find("| 1 | paper | 200 ± 248 (n 3) | 17.5 ± 31.8 (n 2) | 1 / 7 |"),
              std::string::npos)
        << table;
    cli::renderAblationFigure(cells, dir.filePath("a.png"));
    const QImage image(dir.filePath("a.png"));
    EXPECT_EQ(image.size(), QSize(1440, 420));
    EXPECT_TRUE(hasColourNear(image, cli::seriesColour(0)));
    // A CSV without the variant column is refused, naming it.
    QFile g(dir.filePath("plain.csv"));
    ASSERT_TRUE(g.open(QIODevice::WriteOnly));
    g.write("job,maze,steps\n0,m,5\n");
    g.close();
    try {
        cli::readAblation({dir.filePath("plain.csv")});
        ADD_FAILURE() << "no error";
    } catch (const cli::BadInput& e) {
        EXPECT_NE(std::string(e.what()).find("plain.csv:1: no column 'variant'"), std::string::npos)
            << e.what();
    }
}

TEST(StudyData, MalformedRowNamesFileAndLine) {
    QTemporaryDir dir;
    const QString csv = dir.filePath("bad.csv");
    QFile f(csv);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write("job,maze,rows,cols,mode,planner,robots,trials,planning_steps,alpha,beta,gamma,step_"
            "cost,loss,noise,"
            "deadlock,seed,run,robot,trial,leg,steps,deadlocks\n"
            "0,m,10,10,cooperative,dyna-pi,1,5,100,4,0.1,0.97,0.01,0,0,yield,1,1,1,1,forward,12,0\n"
            "0,m,10,10,cooperative,dyna-pi,1,5,100,4,0.1,0.97,0.01,0,0,yield,1,1,1,1,back,x,0\n");
    f.close();
    try {
        cli::readStudy({csv});
        FAIL() << "no error";
    } catch (const cli::BadInput& e) {
        EXPECT_NE(std::string(e.what()).find((csv + ":3").toStdString()), std::string::npos)
            << e.what();
    }
}

TEST(FigureCli, FigureOneWritesTwoPanelsThatAreNotBlank) {
    QTemporaryDir dir;
    const QString out = dir.filePath("f1.png");
    const Result r = runCli({"figure", "1", "--out", out});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QImage image(out);
    EXPECT_EQ(image.size(), QSize(880, 480));
    EXPECT_GT(colours(image), 4);
    EXPECT_TRUE(hasColourNear(image, QColor(30, 34, 44), 12)); // arrows
    EXPECT_TRUE(hasColourNear(image, QColor(28, 30, 36), 12)); // the obstacles
}

TEST(FigureCli, FigureFourChartsBothSeriesOfBothSettings) {
    QTemporaryDir dir;
    const QString out = dir.filePath("f4.png");
    const Result r = runCli({"figure", "4", "--runs", "2", "--out", out});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QImage image(out);
    EXPECT_EQ(image.size(), QSize(1280, 880));
    // Each quarter is a chart with lines: symmetric (series 0) in the step charts, the team's
    // robots.
    for (const QRect quarter : {QRect(0, 0, 640, 440), QRect(0, 440, 640, 440)}) {
        EXPECT_TRUE(hasColourNear(image.copy(quarter), cli::seriesColour(0)));
        EXPECT_TRUE(hasColourNear(image.copy(quarter), cli::seriesColour(2)));
    }
    for (const QRect quarter : {QRect(640, 0, 640, 440), QRect(640, 440, 640, 440)})
        EXPECT_TRUE(hasColourNear(image.copy(quarter), cli::seriesColour(1)));
}

TEST(FigureCli, FigureFiveShowsTheWorldModelsSideBySide) {
    QTemporaryDir dir;
    const QString out = dir.filePath("f5.png");
    const Result r = runCli({"figure", "5", "--out", out});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QImage image(out);
    EXPECT_EQ(image.size(), QSize(1040, 460));
    EXPECT_TRUE(
        hasColourNear(image.copy(0, 40, 520, 420), QColor(196, 200, 208), 6)); // unknown cells
    // The known goal: green (34, 160, 90) at alpha 220 over the white cell.
    EXPECT_TRUE(hasColourNear(image.copy(520, 40, 520, 420), QColor(64, 173, 113), 20));
}

TEST(FigureCli, UnknownFigureIsBadInputAndWritesNothing) {
    QTemporaryDir dir;
    const QString out = dir.filePath("f7.png");
    const Result r = runCli({"figure", "7", "--out", out});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("'7' is not a figure")) << r.err.toStdString();
    EXPECT_FALSE(QFile::exists(out));
    const Result s = runCli({"figure", "study"});
    EXPECT_EQ(s.exitCode, 2);
    EXPECT_TRUE(s.err.contains("--csv")) << s.err.toStdString();
}

TEST(FigureCli, StudyFromARealSweepWritesItsCharts) {
    QTemporaryDir dir;
    const QString config = dir.filePath("tiny.json");
    QFile f(config);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write(QByteArray("{\"mazes\": [\"") + COOPDYNA_MAZE_DIR "/dyna-maze.maze" +
            "\"], \"modes\": [\"cooperative\"], \"robots\": [1, 2], \"loss\": [0, 1], "
            "\"trials\": 2, \"runs\": 2}");
    f.close();
    const QString csv = dir.filePath("tiny.csv");
    const Result sweep = runCli({"sweep", "--config", config, "--out", csv, "--jobs", "1"});
    ASSERT_EQ(sweep.exitCode, 0) << sweep.err.toStdString();
    const Result r = runCli({"figure", "study", "--csv", csv, "--out-dir", dir.filePath("png")});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    for (const char* name :
         {"study-steps.png", "study-speedup.png", "study-deadlocks.png", "study-loss.png"}) {
        const QImage image(dir.filePath("png/") + name);
        EXPECT_FALSE(image.isNull()) << name;
        EXPECT_GT(colours(image), 4) << name;
    }
    EXPECT_EQ(QImage(dir.filePath("png/study-speedup.png")).size(), QSize(1280, 480));
    // The table: one row per team setting (robots 1, 2 x loss 0, 1); a robot alone is its own
    // baseline.
    int rows = 0;
    for (const QString& line : r.out.split('\n')) {
        const QStringList f = line.split('\t');
        if (f.size() != 12 || f[0] == "maze") continue;
        ++rows;
        EXPECT_EQ(f[5], "2") << line.toStdString(); // runs
        if (f[4] == "1") {
            EXPECT_EQ(f[8], "1.00") << line.toStdString();
        }
    }
    EXPECT_EQ(rows, 4) << r.out.toStdString();
}

TEST(FigureCli, StudyWithAMissingCsvIsBadInput) {
    QTemporaryDir dir;
    const Result r =
        runCli({"figure", "study", "--csv", dir.filePath("none.csv"), "--out-dir", dir.path()});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("none.csv: cannot read")) << r.err.toStdString();
}

int main(int argc, char** argv) {
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}

// The deadlock-rule study's numbers (docs/team-rules.md): per arena and rule the total steps per
// run, the last trial, the deadlock events, the capped legs, and the total as a multiple of the
// random rule's; the figure charts both.
TEST(DeadlockRulesData, TotalsLastTrialAndTheRatioToTheRandomRule) {
    QTemporaryDir dir;
    const QString csv = dir.filePath("deadlock-rules.csv");
    QFile f(csv);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write("job,variant,max_steps,run,robot,trial,leg,steps,deadlocks\n"
            "0,maze / yield,100,1,1,1,forward,40,2\n"
            "0,maze / yield,100,1,1,2,forward,10,0\n"
            "0,maze / yield,100,1,2,1,forward,30,1\n"
            "0,maze / yield,100,1,2,2,forward,20,1\n"
            "1,maze / yield,100,2,1,1,forward,60,3\n"
            "1,maze / yield,100,2,1,2,forward,20,0\n"
            "2,maze / random,100,1,1,1,forward,100,9\n" // capped: robot 1's run ends
            "2,maze / random,100,1,2,1,forward,50,4\n"
            "2,maze / random,100,1,2,2,forward,50,2\n");
    f.close();
    const std::vector<cli::AblationCell> cells = cli::readAblation({csv});
    ASSERT_EQ(cells.size(), 2u);
    EXPECT_DOUBLE_EQ(cells[0].total.mean, 90); // runs: 100 and 80
    EXPECT_EQ(cells[0].total.runs, 2);
    EXPECT_DOUBLE_EQ(cells[0].deadlocks.mean, 3.5); // runs: 4 and 3
    EXPECT_EQ(cells[0].lastTrialNumber, 2);
    EXPECT_DOUBLE_EQ(cells[0].lastTrial.mean, 17.5); // run 1: (10 + 20) / 2, run 2: 20
    EXPECT_DOUBLE_EQ(cells[1].total.mean, 200);
    EXPECT_EQ(cells[1].cappedLegs, 1);
    EXPECT_DOUBLE_EQ(cells[1].lastTrial.mean, 50); // only robot 2 had trial 2
    const std::string table = cli::deadlockRulesTable(cells, "random");
    EXPECT_NE(table.find("| maze | yield | 90.0 ± 127.1 (n 2) | (2) 17.5 ± 31.8 (n 2) | 3.5 ± "
                         "6.4 (n 2) | 0 / 6 | 0.450 |"),
              std::string::npos)
        << table;
    EXPECT_NE(table.find("| maze | random | 200 ± 0 (n 1) | (2) 50.0 ± 0.0 (n 1) | 15.0 ± 0.0 "
                         "(n 1) | 1 / 3 | 1.000 |"),
              std::string::npos)
        << table;
    cli::renderDeadlockRulesFigure(cells, "random", dir.filePath("d.png"));
    const QImage image(dir.filePath("d.png"));
    EXPECT_EQ(image.size(), QSize(1440, 420));
    EXPECT_TRUE(hasColourNear(image, cli::seriesColour(0)));
    EXPECT_TRUE(hasColourNear(image, cli::seriesColour(1)));
}

TEST(CurvesData, MeanLegPerTrialOverRunsRobotsAndLegsAndOnePanelPerPrefix) {
    QTemporaryDir dir;
    auto write = [&](const QString& name, const QByteArray& text) {
        QFile f(dir.filePath(name));
        EXPECT_TRUE(f.open(QIODevice::WriteOnly));
        f.write(text);
        return dir.filePath(name);
    };
    const QString a = write("a.csv", "run,robot,trial,leg,steps,deadlocks,forced\n"
                                     "1,1,1,forward,100,0,0\n"
                                     "1,1,1,back,50,0,0\n"
                                     "1,2,1,forward,30,0,0\n"
                                     "2,1,1,forward,20,0,0\n"
                                     "1,1,2,forward,12,0,0\n"
                                     "2,1,2,back,8,0,0\n");
    const cli::Curve c = cli::readCurve(a, "map: rule");
    ASSERT_EQ(c.meanSteps.size(), 2u);
    EXPECT_DOUBLE_EQ(c.meanSteps[0], 50); // (100 + 50 + 30 + 20) / 4 legs
    EXPECT_DOUBLE_EQ(c.meanSteps[1], 10);
    EXPECT_EQ(c.runs, 2);
    const std::string table = cli::curvesTable({c}, 10.0);
    EXPECT_NE(table.find("1\t50.0 (5.00x)"), std::string::npos) << table;
    EXPECT_NE(table.find("2\t10.0 (1.00x)"), std::string::npos) << table;
    // Two panels (the label's prefix), side by side, each with its own colours.
    cli::Curve other = c;
    other.label = "other map: rule";
    cli::renderCurvesFigure({c, other}, 10.0, "t", dir.filePath("c.png"));
    const QImage image(dir.filePath("c.png"));
    EXPECT_EQ(image.size(), QSize(1440, 440));
    EXPECT_TRUE(hasColourNear(image, cli::seriesColour(0)));
    // A malformed row names the file and the line.
    const QString bad =
        write("bad.csv", "run,robot,trial,leg,steps\n1,1,1,forward,9\n1,1,x,back,3\n");
    try {
        cli::readCurve(bad, "bad");
        ADD_FAILURE() << "accepted a bad row";
    } catch (const cli::BadInput& e) {
        EXPECT_NE(std::string(e.what()).find("bad.csv:3:"), std::string::npos) << e.what();
    }
}
