#include "files/MazeFile.h"
#include "planners/PlannerRegistry.h"
#include "rig/RigTrialSupervisor.h"
#include "rig/SimulatedRig.h"
#include "support/CliProcess.h"
#include "team/DeadlockRuleRegistry.h"

#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <cctype>
#include <chrono>
#include <gtest/gtest.h>
#include <stdexcept>
#include <utility>

using namespace coopdyna;
using namespace coopdyna::rig;

namespace {

Maze loadMaze() {
    const MazeLoad load = loadMazeFile(coopdyna::testing::paperTwoRobotsMaze());
    if (!load.maze) throw std::runtime_error(load.error);
    return *load.maze;
}

} // namespace

TEST(SimulatedRigTrial, TwoRobotsCompleteACooperativeTrialNeverSharingACell) {
    const Maze maze = loadMaze();
    ExperimentConfig config;
    config.mode = ExperimentMode::Cooperative;
    config.robots = 2;
    config.trials = 1;
    config.params.planningSteps = 30;
    config.seed = 11;
    RigTrialSupervisor supervisor(maze, config, {}, 1);
    SimulatedRigSettings settings;
    settings.seed = 11;
    SimulatedRig rig(maze, supervisor.homes(), settings);
    std::vector<LegRecord> legs;
    supervisor.onLegEnded = [&](const LegRecord& l) { legs.push_back(l); };
    long sharedSteps = 0;
    const auto wall = std::chrono::steady_clock::now();
    // A high time scale: rig time runs 5000 times faster than the wall clock.
    ASSERT_TRUE(runOnSimulatedRig(rig, supervisor, 5000.0, 7200.0, [&](const SimulatedRig& r) {
        const GroundPose a = r.arena().robot(0).pose(), b = r.arena().robot(1).pose();
        sharedSteps +=
            cellAtGround(a.x, a.y, maze.cellSide()) == cellAtGround(b.x, b.y, maze.cellSide());
    }));
    const double wallSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
    EXPECT_EQ(sharedSteps, 0);
    // The time scale is honoured: the rig did not run faster than asked.
    EXPECT_GE(wallSeconds, rig.time() / 5000.0 * 0.9);
    ASSERT_EQ(legs.size(), 4u);
    for (int robot : {1, 2}) {
        int forward = 0, back = 0;
        for (const LegRecord& l : legs)
            if (l.robot == robot) {
                (l.leg == Leg::Forward ? forward : back) += 1;
                const Cell home = supervisor.homes()[static_cast<std::size_t>(robot - 1)];
                EXPECT_GE(l.steps, *shortestPathLength(maze, home, maze.goal()));
                EXPECT_FALSE(l.capped);
            }
        EXPECT_EQ(forward, 1);
        EXPECT_EQ(back, 1);
    }
    for (const auto& c : rig.arena().contacts())
        EXPECT_NE(c.kind, sim::ContactKind::Robot);
}

TEST(SimulatedRigTrial, CliRunWritesTheExperimentCsv) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString csv = dir.filePath("legs.csv");
    QProcess cli;
    cli.start(COOPDYNA_CLI,
              {"run", "--rig", "sim", "--maze", coopdyna::testing::paperTwoRobotsMaze(), "--robots",
               "2", "--trials", "1", "--planning-steps", "30", "--time-scale", "0", "--seed", "5",
               "--poses", "truth", "--csv", csv});
    ASSERT_TRUE(cli.waitForFinished(60000));
    ASSERT_EQ(cli.exitCode(), 0) << cli.readAllStandardError().toStdString();
    QFile file(csv);
    ASSERT_TRUE(file.open(QIODevice::ReadOnly | QIODevice::Text));
    const QStringList lines = QString::fromUtf8(file.readAll()).split('\n', Qt::SkipEmptyParts);
    ASSERT_EQ(lines.size(), 5);
    EXPECT_EQ(lines[0], "run,robot,trial,leg,steps,deadlocks,forced");
    int forward = 0, back = 0;
    for (int i = 1; i < lines.size(); ++i) {
        const QStringList f = lines[i].split(',');
        ASSERT_EQ(f.size(), 7) << lines[i].toStdString();
        EXPECT_EQ(f[0], "1");
        EXPECT_TRUE(f[1] == "1" || f[1] == "2");
        EXPECT_EQ(f[2], "1");
        forward += f[3] == "forward";
        back += f[3] == "back";
        EXPECT_GE(f[4].toInt(), 7); // paper-two-robots: the goal is at least 7 steps from a home
        EXPECT_GE(f[5].toInt(), 0);
    }
    EXPECT_EQ(forward, 2);
    EXPECT_EQ(back, 2);
}

TEST(SimulatedRigTrial, CliRunsOneRobotOnCameraPoses) {
    QTemporaryDir dir;
    const QString csv = dir.filePath("legs.csv");
    QProcess cli;
    cli.start(COOPDYNA_CLI, {"run", "--maze", QString(COOPDYNA_MAZE_DIR) + "/figure1-4x4.maze",
                             "--mode", "symmetric", "--trials", "1", "--planning-steps", "30",
                             "--time-scale", "0", "--csv", csv});
    ASSERT_TRUE(cli.waitForFinished(60000));
    ASSERT_EQ(cli.exitCode(), 0) << cli.readAllStandardError().toStdString();
    EXPECT_TRUE(cli.readAllStandardOutput().contains("poses: camera"));
    QFile file(csv);
    ASSERT_TRUE(file.open(QIODevice::ReadOnly | QIODevice::Text));
    EXPECT_EQ(QString::fromUtf8(file.readAll()).split('\n', Qt::SkipEmptyParts).size(), 3);
}

namespace {

// Runs `coopdyna-cli run` on the simulated rig (true poses, as fast as possible) and returns its
// stdout and the CSV it wrote.
std::pair<QString, QByteArray> runRig(const QString& planner, const QString& seed) {
    QTemporaryDir dir;
    const QString csv = dir.filePath("legs.csv");
    QProcess cli;
    cli.start(COOPDYNA_CLI, {"run", "--maze", coopdyna::testing::paperTwoRobotsMaze(), "--trials",
                             "1", "--planning-steps", "30", "--time-scale", "0", "--poses", "truth",
                             "--seed", seed, "--planner", planner, "--csv", csv});
    if (!cli.waitForFinished(60000) || cli.exitCode() != 0)
        throw std::runtime_error("run failed: " + cli.readAllStandardError().toStdString());
    QFile file(csv);
    if (!file.open(QIODevice::ReadOnly)) throw std::runtime_error("no CSV");
    return {QString::fromUtf8(cli.readAllStandardOutput()), file.readAll()};
}

} // namespace

TEST(SimulatedRigTrial, CliRunTakesThePlanner) {
    // The same seed gives the same rig run; the planner changes what the robots learn and do.
    const auto [piOut, piCsv] = runRig("dyna-pi", "5");
    const auto [qOut, qCsv] = runRig("dyna-q", "5");
    const auto [qOutAgain, qCsvAgain] = runRig("dyna-q", "5");
    const auto [psOut, psCsv] = runRig("prioritized", "5");
    EXPECT_TRUE(piOut.contains("planner dyna-pi")) << piOut.toStdString();
    EXPECT_TRUE(qOut.contains("planner dyna-q")) << qOut.toStdString();
    EXPECT_TRUE(psOut.contains("planner prioritized")) << psOut.toStdString();
    EXPECT_EQ(qCsv, qCsvAgain);
    EXPECT_NE(piCsv, qCsv);
    EXPECT_NE(piCsv, psCsv);
    for (const QByteArray& csv : {piCsv, qCsv, psCsv})
        EXPECT_EQ(csv.count('\n'), 5) << csv.toStdString(); // header + 2 robots x 2 legs

    QProcess bad;
    bad.start(COOPDYNA_CLI, {"run", "--maze", coopdyna::testing::paperTwoRobotsMaze(), "--planner",
                             "sarsa", "--time-scale", "0"});
    ASSERT_TRUE(bad.waitForFinished(20000));
    EXPECT_EQ(bad.exitCode(), 2);
    EXPECT_TRUE(bad.readAllStandardError().contains("--planner: 'sarsa'"));
}

TEST(SimulatedRigTrial, CliRefusesClassicDynaAndBadRigs) {
    QProcess cli;
    cli.start(COOPDYNA_CLI, {"run", "--maze", coopdyna::testing::paperTwoRobotsMaze(), "--mode",
                             "dyna", "--time-scale", "0"});
    ASSERT_TRUE(cli.waitForFinished(20000));
    EXPECT_EQ(cli.exitCode(), 2);
    EXPECT_TRUE(cli.readAllStandardError().contains("--mode"));
}

namespace {

QByteArray readFile(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

// "rig time 475.0 s, ..." of `run`'s stdout.
double rigTime(const QString& out) {
    const qsizetype at = out.indexOf(QStringLiteral("rig time "));
    return at < 0 ? -1 : out.mid(at + 9).section(' ', 0, 0).toDouble();
}

// The rows of the legs table on `run`'s stdout (after its header line "trial ...").
QString legsTable(const QString& out) {
    const qsizetype at = out.indexOf(QStringLiteral("\ntrial\t"));
    return at < 0 ? QString() : out.mid(at);
}

} // namespace

// `run` on the simulated rig is crash-safe as `experiment` is (issue 26): a run killed at a
// decision (the test hook writes the checkpoint and sends SIGKILL once no robot drives) resumes
// from that decision with the checkpoint's agents, each robot put in its checkpoint cell, and ends
// with the uninterrupted run's legs and table. Fresh agents from that decision, or a run from
// decision 0, would show otherwise: the first learn other tables, the second drives the first
// decisions again (its rig time would be the whole run's).
TEST(SimulatedRigTrial, CliRunKilledAtADecisionResumesThereWithTheCheckpointsAgents) {
    QTemporaryDir dir;
    const QString csv = dir.filePath("legs.csv"), checkpoint = dir.filePath("run.checkpoint");
    const QStringList args{"run",      "--maze",  coopdyna::testing::paperTwoRobotsMaze(),
                           "--trials", "2",       "--time-scale",
                           "0",        "--poses", "truth",
                           "--seed",   "3",       "--csv",
                           csv};
    const auto whole = coopdyna::testing::runCli(args);
    ASSERT_EQ(whole.exitCode, 0) << whole.err.toStdString();
    const QByteArray wholeCsv = readFile(csv);
    ASSERT_EQ(wholeCsv.count('\n'), 9); // header + 2 robots x 2 trials x 2 legs

    const auto killed = coopdyna::testing::runCli(
        args + QStringList{"--checkpoint", checkpoint, "--kill-at-decision", "40"});
    EXPECT_EQ(killed.exitCode, -1); // SIGKILL: no normal exit
    const QByteArray saved = readFile(checkpoint);
    ASSERT_TRUE(saved.contains("\nrun 1 tick 40 robots 2\n")) << saved.left(400).toStdString();
    EXPECT_TRUE(wholeCsv.startsWith(readFile(csv))); // the rows written so far, whole

    // Another option (here the seed) is refused naming the line, and changes neither file.
    QStringList other = args;
    other[other.indexOf("--seed") + 1] = "4";
    const QByteArray csvBefore = readFile(csv);
    const auto refused = coopdyna::testing::runCli(other + QStringList{"--resume", checkpoint});
    EXPECT_EQ(refused.exitCode, 2);
    EXPECT_TRUE(refused.err.contains(":2:1: the checkpoint was written with other options"))
        << refused.err.toStdString();
    EXPECT_EQ(readFile(checkpoint), saved);
    EXPECT_EQ(readFile(csv), csvBefore);

    const auto resumed = coopdyna::testing::runCli(args + QStringList{"--resume", checkpoint});
    ASSERT_EQ(resumed.exitCode, 0) << resumed.err.toStdString();
    EXPECT_TRUE(resumed.err.contains("session-resumed decision=40")) << resumed.err.toStdString();
    EXPECT_EQ(readFile(csv), wholeCsv);
    EXPECT_EQ(legsTable(resumed.out), legsTable(whole.out));
    EXPECT_GT(rigTime(resumed.out), 0);
    EXPECT_LT(rigTime(resumed.out), rigTime(whole.out));
}

// The same for every registered planner and deadlock rule (issue 26's matrix; the names come from
// the registries, so a new plug-in is covered without a change here): killed at decision 20 with
// the planner's and rule's own state in the checkpoint, the resumed run ends with the uninterrupted
// run's legs, bytes and table.
class CliRunKillMatrix : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(CliRunKillMatrix, KilledAtADecisionResumesThereWithTheUninterruptedRunsLegs) {
    const auto& [planner, rule] = GetParam();
    QTemporaryDir dir;
    const QString csv = dir.filePath("legs.csv"), checkpoint = dir.filePath("run.checkpoint");
    const QStringList args{"run",
                           "--maze",
                           coopdyna::testing::paperTwoRobotsMaze(),
                           "--trials",
                           "2",
                           "--time-scale",
                           "0",
                           "--poses",
                           "truth",
                           "--seed",
                           "5",
                           "--planner",
                           QString::fromStdString(planner),
                           "--deadlock",
                           QString::fromStdString(rule),
                           "--csv",
                           csv};
    const auto whole = coopdyna::testing::runCli(args);
    ASSERT_EQ(whole.exitCode, 0) << whole.err.toStdString();
    const QByteArray wholeCsv = readFile(csv);
    ASSERT_EQ(wholeCsv.count('\n'), 9) << wholeCsv.toStdString();

    const auto killed = coopdyna::testing::runCli(
        args + QStringList{"--checkpoint", checkpoint, "--kill-at-decision", "20"});
    ASSERT_EQ(killed.exitCode, -1) << "not killed: " << killed.err.toStdString();
    ASSERT_TRUE(readFile(checkpoint).contains("\nrun 1 tick 20 robots 2\n"));
    EXPECT_TRUE(wholeCsv.startsWith(readFile(csv)));

    const auto resumed = coopdyna::testing::runCli(args + QStringList{"--resume", checkpoint});
    ASSERT_EQ(resumed.exitCode, 0) << resumed.err.toStdString();
    EXPECT_TRUE(resumed.err.contains("session-resumed decision=20")) << resumed.err.toStdString();
    EXPECT_EQ(readFile(csv), wholeCsv);
    EXPECT_EQ(legsTable(resumed.out), legsTable(whole.out));
    EXPECT_GT(rigTime(resumed.out), 0);
    EXPECT_LT(rigTime(resumed.out), rigTime(whole.out));
}

std::vector<std::pair<std::string, std::string>> everyPlannerAndRule() {
    std::vector<std::pair<std::string, std::string>> out;
    for (const coopdyna::PlannerInfo& p : coopdyna::registeredPlanners())
        for (const coopdyna::DeadlockRuleInfo& r : coopdyna::registeredDeadlockRules())
            out.emplace_back(p.name, r.name);
    return out;
}

INSTANTIATE_TEST_SUITE_P(EveryPlannerAndRule, CliRunKillMatrix,
                         ::testing::ValuesIn(everyPlannerAndRule()), [](const auto& info) {
                             std::string name = info.param.first + "_" + info.param.second;
                             for (char& c : name)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return name;
                         });

TEST(SimulatedRigTrial, CliRunCheckpointsNeedTheCsvAndTheSimulatedRig) {
    QTemporaryDir dir;
    const QStringList base{"run",
                           "--maze",
                           coopdyna::testing::paperTwoRobotsMaze(),
                           "--time-scale",
                           "0",
                           "--checkpoint",
                           dir.filePath("c")};
    const auto noCsv = coopdyna::testing::runCli(base);
    EXPECT_EQ(noCsv.exitCode, 2);
    EXPECT_TRUE(noCsv.err.contains("need --csv")) << noCsv.err.toStdString();
    const auto hardware = coopdyna::testing::runCli(
        base + QStringList{"--rig", "hardware", "--csv", dir.filePath("l.csv")});
    EXPECT_EQ(hardware.exitCode, 2);
    EXPECT_TRUE(hardware.err.contains("simulated rig only")) << hardware.err.toStdString();
}

// A team whose round of radio frames would outlast the robots' 0.5 s link-loss stop is refused
// before anything runs (docs/radio-protocol.md, "The team size this allows").
TEST(SimulatedRigTrial, CliRunRefusesATeamTheRadioCannotServeBeforeTheLinkLossStop) {
    const auto refused =
        coopdyna::testing::runCli({"run", "--maze", coopdyna::testing::mazePath("open-12x12.maze"),
                                   "--robots", "49", "--poses", "truth", "--time-scale", "0"});
    EXPECT_EQ(refused.exitCode, 2);
    EXPECT_TRUE(refused.err.contains("at most 48 robots at this baud"))
        << refused.err.toStdString();
}
