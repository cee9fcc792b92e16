#include "support/CliProcess.h"

#include <QDir>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <gtest/gtest.h>

namespace {

using Result = coopdyna::testing::CliResult;
using coopdyna::testing::fileLines;
using coopdyna::testing::runCli;

QString maze(const char* name) {
    return coopdyna::testing::mazePath(name);
}
QStringList lines(const QString& path) {
    return fileLines(path);
}

} // namespace

TEST(ExperimentCli, CsvHasOneRowPerLegWithTheExactHeader) {
    QTemporaryDir dir;
    const QString csv = dir.filePath("legs.csv");
    const Result r = runCli({"experiment", "--maze", maze("dyna-maze.maze"), "--mode", "symmetric",
                             "--trials", "3", "--runs", "2", "--csv", csv});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QStringList rows = lines(csv);
    ASSERT_EQ(rows.size(), 1 + 2 * 3 * 2);
    EXPECT_EQ(rows[0], "run,robot,trial,leg,steps,deadlocks,forced");
    EXPECT_EQ(rows[1].section(',', 0, 3), "1,1,1,forward");
    EXPECT_EQ(rows[2].section(',', 0, 3), "1,1,1,back");
    EXPECT_EQ(rows[12].section(',', 0, 3), "2,1,3,back");
    for (int i = 1; i < rows.size(); ++i)
        EXPECT_GE(rows[i].section(',', 4, 4).toInt(), 14);
    EXPECT_TRUE(r.out.contains("shortest path: robot 1 14"));
}

TEST(ExperimentCli, SameArgumentsSameOutputByteForByte) {
    QTemporaryDir dir;
    const QStringList base{"experiment", "--maze", maze("paper-two-robots.maze"), "--runs", "3",
                           "--trials",   "2"};
    const Result a = runCli(
        base + QStringList{"--csv", dir.filePath("a.csv"), "--trace", dir.filePath("a.trace")});
    const Result b = runCli(
        base + QStringList{"--csv", dir.filePath("b.csv"), "--trace", dir.filePath("b.trace")});
    ASSERT_EQ(a.exitCode, 0) << a.err.toStdString();
    EXPECT_EQ(a.out, b.out);
    EXPECT_EQ(lines(dir.filePath("a.csv")), lines(dir.filePath("b.csv")));
    EXPECT_EQ(lines(dir.filePath("a.trace")), lines(dir.filePath("b.trace")));
    const Result c = runCli(base + QStringList{"--seed", "2"});
    EXPECT_NE(a.out, c.out);
}

TEST(ExperimentCli, TraceHasOneRowPerRobotPerTick) {
    QTemporaryDir dir;
    const QString trace = dir.filePath("t.csv");
    const Result r = runCli({"experiment", "--maze", maze("figure1-4x4.maze"), "--mode",
                             "symmetric", "--trials", "1", "--trace", trace});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    const QStringList rows = lines(trace);
    ASSERT_GT(rows.size(), 6);
    EXPECT_EQ(rows[0], "run,tick,robot,row,col,action,next_row,next_col,kind");
    // Each row continues where the previous one ended, and moves at most one cell.
    for (int i = 2; i < rows.size(); ++i) {
        const QStringList prev = rows[i - 1].split(','), cur = rows[i].split(',');
        ASSERT_EQ(cur.size(), 9);
        EXPECT_EQ(cur[1].toInt(), prev[1].toInt() + 1);
        EXPECT_EQ(cur[3], prev[6]);
        EXPECT_EQ(cur[4], prev[7]);
        const int d =
            std::abs(cur[3].toInt() - cur[6].toInt()) + std::abs(cur[4].toInt() - cur[7].toInt());
        EXPECT_LE(d, 1);
        EXPECT_TRUE(QStringList({"left", "right", "up", "down", "wait"}).contains(cur[5]));
    }
    EXPECT_EQ(rows[1].section(',', 3, 4), "0,0"); // starts at home (0,0), as in Figure 1
}

TEST(ExperimentCli, BadInputExitsTwoAndNamesTheProblem) {
    QTemporaryDir dir;
    const QString bad = dir.filePath("bad.maze");
    {
        QFile f(bad);
        ASSERT_TRUE(f.open(QIODevice::WriteOnly));
        f.write("; a maze\nS..\n.?G\n");
    }
    Result r = runCli({"experiment", "--maze", bad});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains(bad + ":3:2: unexpected character '?'")) << r.err.toStdString();

    r = runCli({"experiment", "--maze", maze("dyna-maze.maze"), "--alpha", "fast"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("--alpha: 'fast' is not a number")) << r.err.toStdString();
    r = runCli({"experiment", "--maze", maze("dyna-maze.maze"), "--loss", "1.5"});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("loss")) << r.err.toStdString();
    r = runCli({"experiment", "--maze", maze("dyna-maze.maze"), "--deadlock", "panic"});
    EXPECT_EQ(r.exitCode, 2);
    r = runCli({"experiment", "--maze", dir.filePath("missing.maze")});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("no such file"));
    r = runCli({"experiment"});
    EXPECT_EQ(r.exitCode, 2);
    r = runCli({"no-such-command"});
    EXPECT_EQ(r.exitCode, 2);
    // Nothing was written for a refused run.
    const QString csv = dir.filePath("never.csv");
    r = runCli({"experiment", "--maze", bad, "--csv", csv});
    EXPECT_FALSE(QFile::exists(csv));
}

TEST(ExperimentCli, MaxStepsIsReportedAndTheRunStillEnds) {
    QTemporaryDir dir;
    const QString csv = dir.filePath("capped.csv");
    const Result r = runCli({"experiment", "--maze", maze("dyna-maze.maze"), "--mode", "symmetric",
                             "--max-steps", "10", "--csv", csv});
    EXPECT_EQ(r.exitCode, 0);
    EXPECT_TRUE(r.err.contains("reached --max-steps 10")) << r.err.toStdString();
    const QStringList rows = lines(csv);
    ASSERT_EQ(rows.size(), 2);
    EXPECT_EQ(rows[1], "1,1,1,forward,10,0,0");
    EXPECT_TRUE(r.out.contains("capped legs: 1 (reached --max-steps 10; counted with 10 steps)"))
        << r.out.toStdString();
}

namespace {

// The `rules:` line `experiment` prints: the rules as the first run's engine holds them (read
// back from its agent's parameters and the executor's config).
QString rulesLine(const QStringList& extra) {
    QStringList args{"experiment", "--maze", maze("dyna-maze.maze"), "--mode", "symmetric",
                     "--trials",   "1",      "--planning-steps",     "5"};
    args += extra;
    const Result r = runCli(args);
    EXPECT_EQ(r.exitCode, 0) << r.err.toStdString();
    for (const QString& line : r.out.split('\n'))
        if (line.startsWith("rules: ")) return line.mid(7);
    ADD_FAILURE() << "no rules line in " << r.out.toStdString();
    return {};
}

// The project's discount is chosen from the maze's size (6x9: 1 - 1/15); its planner is
// prioritized sweeping (with its own parameter), the paper's Dyna-PI.
const QString kProject =
    "planner prioritized alpha 4 beta 0.1 gamma 0.933333 (auto) planning-steps 5 "
    "step-cost "
    "0.01 policy-limit 8 revisit-scale 4 dead-ends keep sharing oriented "
    "mark-free-on-receipt on deadlock yield deadlock-events extended sweep-policy values";
const QString kPaper = "planner dyna-pi alpha 4 beta 0.1 gamma 0.9 planning-steps 5 step-cost 0 "
                       "policy-limit none revisit-scale 0 dead-ends transform sharing paper "
                       "mark-free-on-receipt off deadlock random deadlock-events paper";

} // namespace

TEST(ExperimentCli, RulesPresetsReachTheEngine) {
    EXPECT_EQ(rulesLine({}), kProject);
    EXPECT_EQ(rulesLine({"--rules", "project"}), kProject);
    EXPECT_EQ(rulesLine({"--rules", "paper"}), kPaper);
}

// Every switch, set the other way from each preset, reaches the engine: from the paper, the
// project's value of each rule gives the project; from the project, the paper's gives the paper.
TEST(ExperimentCli, EveryRuleOptionOverridesThePreset) {
    const QStringList toProject{"--planner",
                                "prioritized",
                                "--sweep-policy",
                                "values",
                                "--gamma",
                                "auto",
                                "--step-cost",
                                "0.01",
                                "--policy-limit",
                                "8",
                                "--revisit-scale",
                                "4",
                                "--dead-ends",
                                "keep",
                                "--sharing",
                                "oriented",
                                "--mark-free-on-receipt",
                                "on",
                                "--deadlock",
                                "yield",
                                "--deadlock-events",
                                "extended"};
    const QStringList toPaper{"--planner",
                              "dyna-pi",
                              "--gamma",
                              "0.9",
                              "--step-cost",
                              "0",
                              "--policy-limit",
                              "none",
                              "--revisit-scale",
                              "0",
                              "--dead-ends",
                              "transform",
                              "--sharing",
                              "paper",
                              "--mark-free-on-receipt",
                              "off",
                              "--deadlock",
                              "random",
                              "--deadlock-events",
                              "paper"};
    EXPECT_EQ(rulesLine(QStringList{"--rules", "paper"} + toProject), kProject);
    EXPECT_EQ(rulesLine(QStringList{"--rules", "project"} + toPaper), kPaper);
    // One at a time: the paper plus a step cost is the paper with only the step cost changed.
    QString paperWithCost = kPaper;
    paperWithCost.replace("step-cost 0 ", "step-cost 0.01 ");
    EXPECT_EQ(rulesLine({"--rules", "paper", "--step-cost", "0.01"}), paperWithCost);
    // The old flag still works, and the parameters the preset pins can be changed too.
    QString transformed = kProject;
    transformed.replace("dead-ends keep", "dead-ends transform");
    EXPECT_EQ(rulesLine({"--transform-dead-ends"}), transformed);
    QString gamma = kPaper;
    gamma.replace("gamma 0.9", "gamma 0.95");
    EXPECT_EQ(rulesLine({"--rules", "paper", "--gamma", "0.95"}), gamma);
    // An explicit discount overrides the project's auto, and auto the paper's 0.9.
    QString fixed = kProject;
    fixed.replace("gamma 0.933333 (auto)", "gamma 0.95");
    EXPECT_EQ(rulesLine({"--gamma", "0.95"}), fixed);
    QString paperAuto = kPaper;
    paperAuto.replace("gamma 0.9", "gamma 0.933333 (auto)");
    EXPECT_EQ(rulesLine({"--rules", "paper", "--gamma", "auto"}), paperAuto);
}

// The prioritized planner's policy rule: the project's sets the row from the action values, the
// paper preset keeps Dyna-PI's accumulated step, and the option overrides either.
TEST(ExperimentCli, SweepPolicyFollowsThePresetAndTheOption) {
    const QStringList ps{"--planner", "prioritized"};
    EXPECT_TRUE(rulesLine(ps).endsWith(" sweep-policy values"));
    EXPECT_TRUE(rulesLine(ps + QStringList{"--rules", "paper"}).endsWith(" sweep-policy td"));
    EXPECT_TRUE(rulesLine(ps + QStringList{"--sweep-policy", "td"}).endsWith(" sweep-policy td"));
    EXPECT_TRUE(rulesLine(ps + QStringList{"--rules", "paper", "--sweep-policy", "values"})
                    .endsWith(" sweep-policy values"));
}

// --sweep-focus: off in both presets (the rules line as before), shown when asked for.
TEST(ExperimentCli, SweepFocusIsShownWhenAskedFor) {
    const QStringList ps{"--planner", "prioritized"};
    EXPECT_FALSE(rulesLine(ps).contains("sweep-focus"));
    EXPECT_FALSE(rulesLine(ps + QStringList{"--rules", "paper"}).contains("sweep-focus"));
    EXPECT_TRUE(rulesLine(ps + QStringList{"--sweep-focus", "robot"})
                    .endsWith(" sweep-policy values sweep-focus robot"));
}

TEST(ExperimentCli, BadRuleValuesExitTwoNamingTheOption) {
    const QStringList base{"experiment", "--maze", maze("dyna-maze.maze"), "--mode", "symmetric"};
    const QList<QPair<QStringList, QString>> cases{
        {{"--rules", "literal"}, "--rules: 'literal' is not paper or project"},
        {{"--sharing", "phase"}, "--sharing: 'phase' is not oriented or paper"},
        {{"--mark-free-on-receipt", "yes"}, "--mark-free-on-receipt: 'yes' is not on or off"},
        {{"--dead-ends", "some"}, "--dead-ends: 'some' is not keep or transform"},
        {{"--sweep-policy", "max"}, "--sweep-policy: 'max' is not values or td"},
        {{"--sweep-focus", "near"}, "--sweep-focus: 'near' is not none or robot"},
        {{"--planner", "dyna-q", "--alpha", "4", "--policy-limit", "none"},
         "dyna-q with alpha above 1 needs a policy limit"},
        {{"--deadlock-events", "all"}, "--deadlock-events: 'all' is not extended or paper"},
        {{"--policy-limit", "-1"}, "--policy-limit: must be positive, or none for no bound"},
        {{"--dead-ends", "keep", "--transform-dead-ends"},
         "--transform-dead-ends contradicts --dead-ends keep"},
    };
    for (const auto& [extra, message] : cases) {
        const Result r = runCli(base + extra);
        EXPECT_EQ(r.exitCode, 2) << extra.join(' ').toStdString();
        EXPECT_TRUE(r.err.contains(message)) << r.err.toStdString();
    }
}

// `run` (the simulated rig) takes the same rules options: the preset and an override reach it.
TEST(RunCli, RulesPresetAndOverridesReachTheRig) {
    QTemporaryDir dir;
    const QString csv = dir.filePath("rig.csv");
    const Result r = runCli({"run", "--maze", maze("figure1-4x4.maze"), "--mode", "symmetric",
                             "--trials", "1", "--poses", "truth", "--time-scale", "0", "--rules",
                             "paper", "--step-cost", "0.01", "--csv", csv});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    QString expected = kPaper;
    expected.replace("planning-steps 5", "planning-steps 100")
        .replace("step-cost 0 ", "step-cost 0.01 ");
    EXPECT_TRUE(r.out.contains("rules: " + expected + "\n")) << r.out.toStdString();
    EXPECT_EQ(lines(csv).value(0), "run,robot,trial,leg,steps,deadlocks,forced");
}

// Every command's --help names it as it is typed (Qt's usage line names only the program, and
// `coopdyna-cli [options]` is no command); the top-level --help lists the commands.
TEST(ExperimentCli, EachCommandsHelpNamesTheCommand) {
    for (const QStringList& command :
         {QStringList{"run"}, QStringList{"experiment"}, QStringList{"bench"},
          QStringList{"calibrate"}, QStringList{"calibrate-camera"}, QStringList{"track"},
          QStringList{"sweep"}, QStringList{"sweep", "merge"}, QStringList{"sweep", "slurm"},
          QStringList{"maze", "import"}, QStringList{"maze", "generate"}}) {
        const coopdyna::testing::CliResult r =
            coopdyna::testing::runCli(command + QStringList{"--help"});
        EXPECT_EQ(r.exitCode, 0) << command.join(' ').toStdString() << ": " << r.err.toStdString();
        const QString usage =
            QStringLiteral("Usage: coopdyna-cli %1 [options]").arg(command.join(' '));
        EXPECT_TRUE(r.out.startsWith(usage)) << r.out.left(200).toStdString();
    }
    const coopdyna::testing::CliResult top = coopdyna::testing::runCli({"--help"});
    EXPECT_EQ(top.exitCode, 0);
    EXPECT_TRUE(top.out.contains("usage: coopdyna-cli COMMAND")) << top.out.toStdString();
    EXPECT_TRUE(top.out.contains("  run ")) << top.out.toStdString();
}

// `bench estop` measures on a real pty (docs/performance-rig.md); bad counts are refused by name
// before any port is opened, and a bad `what` lists every bench.
TEST(ExperimentCli, BenchRefusesBadInputNamingTheProblem) {
    const coopdyna::testing::CliResult zero =
        coopdyna::testing::runCli({"bench", "estop", "--engagements", "0"});
    EXPECT_EQ(zero.exitCode, 2);
    EXPECT_TRUE(zero.err.contains("--engagements")) << zero.err.toStdString();
    const coopdyna::testing::CliResult what = coopdyna::testing::runCli({"bench", "nothing"});
    EXPECT_EQ(what.exitCode, 2);
    EXPECT_TRUE(what.err.contains("bench estop")) << what.err.toStdString();
}
