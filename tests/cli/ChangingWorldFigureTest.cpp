// Tests of `coopdyna-cli figure blocking|shortcut` (issue 29): the book's settings, the
// cumulative reward it averages, and the PNG and table the real command writes.
#include "cli/ChangingWorldFigure.h"

#include "cli/CliSupport.h"
#include "planners/DynaPiPlannerName.h"
#include "support/CliProcess.h"

#include <QFile>
#include <QImage>
#include <QTemporaryDir>
#include <gtest/gtest.h>

using namespace coopdyna;

TEST(BookFigureData, TheBooksSettingsForEachMethod) {
    const cli::BookExperiment shortcut = cli::bookExperiment("shortcut");
    EXPECT_EQ(shortcut.change, 3000);
    EXPECT_EQ(shortcut.budget, 6000);
    EXPECT_EQ(shortcut.planningSteps, 50);
    EXPECT_DOUBLE_EQ(shortcut.kappa, 1e-3);
    EXPECT_TRUE(shortcut.before.isObstacle({3, 8}));
    EXPECT_FALSE(shortcut.after.isObstacle({3, 8}));
    EXPECT_EQ(shortcut.before.goal(), Cell(0, 8));
    const cli::BookExperiment blocking = cli::bookExperiment("blocking");
    EXPECT_EQ(blocking.change, 1000);
    EXPECT_EQ(blocking.planningSteps, 10);
    EXPECT_FALSE(blocking.before.isObstacle({3, 8}));
    EXPECT_TRUE(blocking.after.isObstacle({3, 8}));
    EXPECT_THROW(cli::bookExperiment("maze"), cli::BadInput);

    const ExperimentConfig plus = cli::bookConfig(shortcut, "q-plus", "tried", 3, 7);
    EXPECT_EQ(plus.mode, ExperimentMode::Dyna);
    EXPECT_EQ(plus.robots, 1);
    EXPECT_EQ(plus.runs, 3);
    EXPECT_DOUBLE_EQ(plus.params.alpha, 1);
    EXPECT_DOUBLE_EQ(plus.params.gamma, 0.95);
    EXPECT_DOUBLE_EQ(plus.params.stepCost, 0);
    EXPECT_EQ(plus.params.planningSteps, 50);
    EXPECT_EQ(*plus.params.plannerOptions.find("kappa"), "0.001");
    EXPECT_EQ(*plus.params.plannerOptions.find("epsilon"), "0.1");
    EXPECT_EQ(*plus.params.plannerOptions.find("q-model"), "tried");
    EXPECT_EQ(plus.stepBudget, 6000);
    ASSERT_EQ(plus.changes.size(), 1u);
    EXPECT_EQ(plus.changes[0].step, 3000);
    const ExperimentConfig pi = cli::bookConfig(shortcut, "pi-bonus", "map", 3, 7);
    EXPECT_EQ(*pi.params.plannerOptions.find("pi-bonus"), "0.001");
    EXPECT_EQ(pi.params.planner, kDynaPiPlannerName);
    EXPECT_DOUBLE_EQ(pi.params.alpha, 4); // Dyna-PI's own
    EXPECT_EQ(*cli::bookConfig(shortcut, "pi", "map", 3, 7).params.plannerOptions.find("pi-bonus"),
              "0");
}

// The curve counts goal arrivals: 0 at the start, never falling, at most one per shortest path;
// after the shortcut opens Dyna-Q+'s curve rises faster than Dyna-Q's (Figure 8.5).
TEST(BookFigureData, CumulativeRewardCountsArrivalsAndDynaQPlusTakesTheShortcut) {
    const cli::BookExperiment e = cli::bookExperiment("shortcut");
    const std::vector<double> q = cli::cumulativeReward(e, cli::bookConfig(e, "q", "map", 6, 1));
    const std::vector<double> plus =
        cli::cumulativeReward(e, cli::bookConfig(e, "q-plus", "map", 6, 1));
    ASSERT_EQ(q.size(), 6001u);
    EXPECT_EQ(q[0], 0);
    for (std::size_t t = 1; t < q.size(); ++t)
        ASSERT_GE(q[t], q[t - 1]);
    EXPECT_LE(q[3000], 3000.0 / 16 + 1e-9); // the long way is 16 steps
    EXPECT_GT(q[6000], 100);
    EXPECT_GT(plus[6000] - plus[3000], 1.15 * (q[6000] - q[3000]));
}

TEST(FigureCli, ShortcutFigureWritesThePngAndTheTable) {
    QTemporaryDir dir;
    const QString out = dir.filePath("shortcut.png");
    const coopdyna::testing::CliResult r =
        coopdyna::testing::runCli({"figure", "shortcut", "--runs", "2", "--out", out});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QImage image(out);
    ASSERT_FALSE(image.isNull());
    EXPECT_GT(image.width(), 600);
    for (const char* method :
         {"\nDyna-Q\t", "\nDyna-Q+\t", "\nDyna-PI\t", "\nDyna-PI with bonus\t"})
        EXPECT_TRUE(r.out.contains(method)) << method << r.out.toStdString();
    EXPECT_TRUE(r.out.contains("step 2000\tstep 4000\tstep 6000")) << r.out.toStdString();

    QFile bad(dir.filePath("book-blocking-dyna-q.csv"));
    ASSERT_TRUE(bad.open(QIODevice::WriteOnly));
    bad.write("step,cumulative_reward\n0,0\n10;1\n");
    bad.close();
    const coopdyna::testing::CliResult b =
        coopdyna::testing::runCli({"figure", "blocking", "--runs", "1", "--reference", dir.path(),
                                   "--out", dir.filePath("b.png")});
    EXPECT_EQ(b.exitCode, 2);
    EXPECT_TRUE(b.err.contains("book-blocking-dyna-q.csv:3")) << b.err.toStdString();
    const coopdyna::testing::CliResult m = coopdyna::testing::runCli(
        {"figure", "shortcut", "--q-model", "book", "--out", dir.filePath("m.png")});
    EXPECT_EQ(m.exitCode, 2);
    EXPECT_TRUE(m.err.contains("'book' is not map or tried")) << m.err.toStdString();
}
