// Kill -9 and resume through the one run session (issue 26), for every registered planner and
// deadlock rule: the real `coopdyna` binary runs a grid session, is killed with SIGKILL once its
// checkpoint counts legs, and `coopdyna --resume` finishes it; legs.csv is then the uninterrupted
// run's, byte for byte. On the simulated rig the killed run, resumed, goes on from the
// checkpoint's decision, and the recording (as `coopdyna-cli replay --verify` reads it)
// re-derives every decision after the resume from the checkpoint's agents.
#include "experiment/Checkpoint.h"
#include "experiment/GridExecutor.h"
#include "files/ExperimentCheckpointFile.h"
#include "files/ExperimentConfigJson.h"
#include "files/MazeFile.h"
#include "files/SessionResume.h"
#include "planners/PlannerRegistry.h"
#include "support/CliProcess.h"
#include "support/FileBytes.h"
#include "support/RecordingVerify.h"
#include "support/ShippedMaze.h"
#include "team/DeadlockRuleRegistry.h"

#include <QDir>
#include <QJsonDocument>
#include <QProcess>
#include <QSettings>
#include <QTemporaryDir>
#include <QTest>

using namespace coopdyna;

namespace {

// The run each case records: planner and rule given, everything its numbers rely on named.
ExperimentConfig caseConfig(const std::string& planner, const std::string& rule, int trials) {
    ExperimentConfig c;
    c.mode = ExperimentMode::Cooperative;
    c.robots = 2;
    c.trials = trials;
    c.params.planner = planner;
    applyPlannerDefaults(c.params, {});
    c.params.planningSteps = 20;
    c.deadlock = rule;
    c.seed = 23;
    return c;
}

// A fresh user for each program run: its settings hold the trial config (the window starts from
// them), its data folder is the test's.
QProcessEnvironment userWith(const QTemporaryDir& tmp, const ExperimentConfig& config) {
    const QString home = tmp.filePath(QStringLiteral("user"));
    QDir().mkpath(home + QStringLiteral("/config/coopdyna"));
    {
        QSettings s(home + QStringLiteral("/config/coopdyna/coopdyna.conf"), QSettings::IniFormat);
        s.setValue(QStringLiteral("trial/config"),
                   QJsonDocument(experimentConfigToJson(config, ConfigJsonKeys::Session))
                       .toJson(QJsonDocument::Compact));
        s.sync();
    }
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
    env.insert(QStringLiteral("XDG_CONFIG_HOME"), home + QStringLiteral("/config"));
    env.insert(QStringLiteral("XDG_DATA_HOME"), home + QStringLiteral("/data"));
    return env;
}

// The checkpoint's legs once it is readable (it is replaced whole, never torn), or -1.
long checkpointLegs(const QString& session) {
    try {
        return loadExperimentCheckpoint(sessionCheckpointPath(session)).csvRows;
    } catch (const std::exception&) {
        return -1;
    }
}

const QString kGui = QStringLiteral(COOPDYNA_GUI_BINARY);

Maze rigMaze() {
    return testing::mazeOrFail(QStringLiteral(COOPDYNA_MAZE_DIR "/figure1-4x4.maze"));
}

void everyPlannerAndRule() {
    QTest::addColumn<QString>("planner");
    QTest::addColumn<QString>("rule");
    for (const PlannerInfo& p : registeredPlanners())
        for (const DeadlockRuleInfo& r : registeredDeadlockRules())
            QTest::newRow((p.name + "/" + r.name).c_str())
                << QString::fromStdString(p.name) << QString::fromStdString(r.name);
}

} // namespace

class GuiKillResumeTest : public QObject {
    Q_OBJECT

private slots:
    void aGridSessionKilledAndResumedEndsAsTheUninterruptedOne_data() { everyPlannerAndRule(); }

    void aGridSessionKilledAndResumedEndsAsTheUninterruptedOne() {
        QFETCH(QString, planner);
        QFETCH(QString, rule);
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const ExperimentConfig config = caseConfig(planner.toStdString(), rule.toStdString(), 8);
        const QProcessEnvironment env = userWith(tmp, config);
        const QString whole = tmp.filePath(QStringLiteral("whole"));
        const QString killed = tmp.filePath(QStringLiteral("killed"));

        // 1. Uninterrupted, as fast as it goes.
        const testing::CliResult w =
            testing::runProgram(kGui,
                                {"--grid", "--autostart", "--speed", "max", "--record-dir", whole,
                                 "--quit-when-finished"},
                                env, 60000);
        QVERIFY2(w.exitCode == 0, qPrintable(w.err));
        const QByteArray wholeCsv = testing::fileBytes(whole + QStringLiteral("/legs.csv"));
        QCOMPARE(long(wholeCsv.count('\n')) - 1, long(config.robots * config.trials * 2));

        // 2. The same run, slowed so that it is killed in its middle: SIGKILL once the checkpoint
        // counts some legs (the window checkpoints after legs end, at most once a second).
        QProcess run;
        run.setProcessEnvironment(env);
        run.start(kGui, {"--grid", "--autostart", "--speed", "150", "--record-dir", killed});
        QVERIFY(run.waitForStarted(10000));
        QVERIFY2(QTest::qWaitFor([&] { return checkpointLegs(killed) >= 2; }, 60000),
                 "no checkpoint counted two legs");
        QVERIFY2(run.state() == QProcess::Running, "the run ended before it could be killed");
        run.kill(); // SIGKILL: no destructor, no flush
        QVERIFY(run.waitForFinished(10000));
        QCOMPARE(run.exitStatus(), QProcess::CrashExit);
        const long kept = checkpointLegs(killed);
        QVERIFY2(kept >= 2 && kept < long(config.robots * config.trials * 2),
                 qPrintable(QStringLiteral("the checkpoint counts %1 legs").arg(kept)));

        // 3. Resumed by a new process, to the end.
        const testing::CliResult r = testing::runProgram(
            kGui, {"--resume", killed, "--speed", "max", "--quit-when-finished"}, env, 60000);
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        QCOMPARE(testing::fileBytes(killed + QStringLiteral("/legs.csv")), wholeCsv);
        QVERIFY(testing::fileBytes(killed + QStringLiteral("/events.log"))
                    .contains("resumed from its checkpoint"));
    }

    void aRigSessionKilledAndResumedGoesOnFromItsCheckpointsDecisionAndAgents_data() {
        everyPlannerAndRule();
    }

    void aRigSessionKilledAndResumedGoesOnFromItsCheckpointsDecisionAndAgents() {
#ifdef COOPDYNA_SANITIZER_BUILD
        QSKIP("a real-time trial in a sanitizer-built child process (as RigSessionResumeTest)");
#endif
        QFETCH(QString, planner);
        QFETCH(QString, rule);
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        ExperimentConfig config = caseConfig(planner.toStdString(), rule.toStdString(), 3);
        config.params.planningSteps = 10;
        const QProcessEnvironment env = userWith(tmp, config);
        const QString killed = tmp.filePath(QStringLiteral("killed"));
        const QString maze = QStringLiteral(COOPDYNA_MAZE_DIR "/figure1-4x4.maze");

        // 1. The simulated rig, killed with SIGKILL once the checkpoint counts a leg.
        QProcess run;
        run.setProcessEnvironment(env);
        run.start(kGui, {"--maze", maze, "--rig", "sim", "--time-scale", "50", "--record-dir",
                         killed, "--autostart"});
        QVERIFY(run.waitForStarted(10000));
        QVERIFY2(QTest::qWaitFor([&] { return checkpointLegs(killed) >= 1; }, 60000),
                 "no checkpoint counted a leg");
        QVERIFY2(run.state() == QProcess::Running, "the run ended before it could be killed");
        run.kill();
        QVERIFY(run.waitForFinished(10000));
        const ExperimentCheckpoint checkpoint =
            loadExperimentCheckpoint(sessionCheckpointPath(killed));
        GridExecutor reference(rigMaze(), config, 1);
        restoreCheckpoint(reference, checkpoint.executor, "checkpoint");
        QVERIFY(reference.ticks() > 0 && !reference.finished());

        // 2. Resumed by a new process: it says the checkpoint's decision, goes on past it (a later
        // checkpoint), and is killed too; the recording re-derives every decision after the
        // resume from the checkpoint's agents (a run on the rig is real time: to its end would
        // take a minute for the slower learners, and the end adds nothing to what is checked).
        QProcess resumed;
        resumed.setProcessEnvironment(env);
        resumed.start(kGui, {"--resume", killed, "--time-scale", "50"});
        QVERIFY(resumed.waitForStarted(10000));
        const QString resumedLine =
            QStringLiteral("from its checkpoint at decision %1 ").arg(reference.ticks());
        const auto decisionsNow = [&] {
            try {
                GridExecutor now(rigMaze(), config, 1);
                restoreCheckpoint(
                    now, loadExperimentCheckpoint(sessionCheckpointPath(killed)).executor, "now");
                return now.ticks();
            } catch (const std::exception&) {
                return -1L;
            }
        };
        QVERIFY2(QTest::qWaitFor([&] { return decisionsNow() > reference.ticks(); }, 60000),
                 "the resumed run wrote no later checkpoint");
        QVERIFY(testing::fileBytes(killed + QStringLiteral("/events.log"))
                    .contains(resumedLine.toUtf8()));
        resumed.kill();
        QVERIFY(resumed.waitForFinished(10000));
        const testing::RecordingCheck check = testing::verifySession(killed);
        QVERIFY2(check.problem.isEmpty(), qPrintable(check.problem));
        QCOMPARE(check.runs, 2); // the killed run and its continuation
    }
};

QTEST_GUILESS_MAIN(GuiKillResumeTest)
#include "GuiKillResumeTest.moc"
