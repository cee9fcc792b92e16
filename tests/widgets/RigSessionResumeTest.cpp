// Rig sessions survive SIGKILL (issue 7): the real `coopdyna` binary records a trial on the
// simulated rig and is killed mid-trial; every file of its session folder parses, and a new window
// resumes it from checkpoint.txt (`--resume SESSION`): the learned tables are the checkpoint's, the
// kept legs.csv rows stay byte for byte, the cut tail goes and the trial runs to its end. A grid
// session offered to the rig's resume and a rig session offered to the grid's are refused, naming
// the file. On the hardware path (coopdyna-robotsim), a resumed session drives no robot that is not
// in its checkpoint cell, and says where it must go.
#include "ArenaView.h"
#include "MainWindow.h"
#include "NoticeBanner.h"
#include "TrialControlsPanel.h"
#include "WindowBackends.h"
#include "experiment/Checkpoint.h"
#include "files/ExperimentCheckpointFile.h"
#include "files/MazeFile.h"
#include "files/SessionResume.h"
#include "support/RecordingVerify.h"
#include "support/TestSettings.h"

#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QSettings>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <map>
#include <set>
#include <tuple>

using namespace coopdyna;

namespace {

Maze rigResumeMaze() {
    const MazeLoad load = loadMazeFile(QStringLiteral(COOPDYNA_MAZE_DIR "/figure1-4x4.maze"));
    if (!load.maze) qFatal("%s", load.error.c_str());
    return *load.maze;
}

// Two robots, three trials: a whole rig run takes a few seconds at time scale 50.
ExperimentConfig rigResumeConfig() {
    ExperimentConfig c;
    c.mode = ExperimentMode::Cooperative;
    c.robots = 2;
    c.trials = 3;
    c.params.planningSteps = 10;
    c.seed = 12;
    return c;
}

QByteArray fileBytes(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

long csvRowsIn(const QByteArray& text) {
    return text.count('\n') - 1;
}

std::optional<QString> robotsimLine(QProcess& p, int ms) {
    if (!QTest::qWaitFor([&] { return p.canReadLine() || p.waitForReadyRead(10); }, ms))
        return std::nullopt;
    return QString::fromUtf8(p.readLine()).trimmed();
}

} // namespace

class RigSessionResumeTest : public QObject {
    Q_OBJECT

    QTemporaryDir tmp_;

    GuiOptions windowOptions(const QString& recordDir) const {
        GuiOptions o;
        o.recordDir = recordDir;
        o.screenshot =
            tmp_.filePath(QStringLiteral("unused.png")); // no settings written, no dialogs
        o.timeScale = 50.0;
        return o;
    }

private slots:
    void initTestCase() {
        QVERIFY(tmp_.isValid());
        coopdyna::testing::useTestSettings();
    }

    void aRigSessionKilledMidTrialResumesFromItsCheckpointAndFinishes() {
#ifdef COOPDYNA_SANITIZER_BUILD
        // The child is the sanitizer-built GUI running a real-time simulated trial; under ASan its
        // simulated camera renders too slowly for the trial to reach 4 legs in the test's time (the
        // first CI run with this test: none in 30 s). The in-process cases below run under ASan.
        QSKIP("a real-time trial in a sanitizer-built child process (docs/reliability.md, "
              "Sanitizers)");
#endif
        const QString dir = tmp_.filePath(QStringLiteral("killed"));
        const QString legs = QDir(dir).filePath(QStringLiteral("legs.csv"));
        const QString checkpointPath = sessionCheckpointPath(dir);

        // 1. The application itself, on the simulated rig, with the trial settings in its own
        // (isolated) settings file; SIGKILLed once a few legs have ended and been checkpointed.
        const QString config = tmp_.filePath(QStringLiteral("xdg-config"));
        {
            QSettings s(config + QStringLiteral("/coopdyna/coopdyna.conf"), QSettings::IniFormat);
            s.setValue(QStringLiteral("trial/config"),
                       QString::fromUtf8(QJsonDocument(experimentConfigJson(rigResumeConfig()))
                                             .toJson(QJsonDocument::Compact)));
        }
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert(QStringLiteral("XDG_CONFIG_HOME"), config);
        env.insert(QStringLiteral("XDG_DATA_HOME"), tmp_.filePath(QStringLiteral("xdg-data")));
        env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
        QProcess victim;
        victim.setProcessEnvironment(env);
        victim.setProcessChannelMode(QProcess::MergedChannels);
        victim.start(QStringLiteral(COOPDYNA_GUI_BINARY),
                     {QStringLiteral("--maze"),
                      QStringLiteral(COOPDYNA_MAZE_DIR "/figure1-4x4.maze"),
                      QStringLiteral("--rig"), QStringLiteral("sim"),
                      QStringLiteral("--time-scale"), QStringLiteral("50"),
                      QStringLiteral("--record-dir"), dir, QStringLiteral("--autostart")});
        QVERIFY(victim.waitForStarted(10000));
        const auto checkpointedRows = [&] {
            try {
                return loadExperimentCheckpoint(checkpointPath).csvRows;
            } catch (const std::exception&) {
                return -1L;
            }
        };
        QVERIFY2(QTest::qWaitFor([&] { return checkpointedRows() >= 4; }, 30000),
                 victim.readAll().constData());
        QVERIFY2(victim.state() == QProcess::Running,
                 "the trial must still be going when it is killed");
        victim.kill(); // SIGKILL
        QVERIFY(victim.waitForFinished(10000));
        QCOMPARE(victim.exitStatus(), QProcess::CrashExit);

        // 2. Every file of the folder parses.
        const QStringList files = QDir(dir).entryList(QDir::Files);
        QVERIFY2(files.size() == 6, qPrintable(files.join(' ')));
        // recording.log (issue 30): what the kill left verifies up to its last whole record.
        const testing::RecordingCheck killed = testing::verifySession(dir);
        QVERIFY2(killed.problem.isEmpty(), qPrintable(killed.problem));
        QVERIFY(killed.decisions > 0);
        QVERIFY(loadMazeFile(QDir(dir).filePath(QStringLiteral("run-1.maze"))).maze.has_value());
        QJsonParseError parse{};
        QVERIFY(QJsonDocument::fromJson(
                    fileBytes(QDir(dir).filePath(QStringLiteral("run-1-parameters.json"))), &parse)
                    .isObject());
        const QByteArray events = fileBytes(QDir(dir).filePath(QStringLiteral("events.log")));
        QVERIFY(events.endsWith('\n'));
        const QByteArray killedCsv = fileBytes(legs);
        QVERIFY(killedCsv.endsWith('\n')); // whole rows only: each is written and flushed at once
        QCOMPARE(long(readLegsCsvPrefix(legs, csvRowsIn(killedCsv)).legs.size()),
                 csvRowsIn(killedCsv));
        const ExperimentCheckpoint checkpoint = loadExperimentCheckpoint(checkpointPath);
        QVERIFY(checkpoint.options.rfind("rig-session ", 0) == 0);
        QCOMPARE(checkpoint.run, 1);
        QVERIFY(checkpoint.csvRows <= csvRowsIn(killedCsv));
        QString error;
        QVERIFY2(loadSessionResume(dir, error, SessionKind::Rig).has_value(), qPrintable(error));
        QCOMPARE(sessionCheckpointKind(dir), std::optional<SessionKind>(SessionKind::Rig));

        // What a kill mid-write would leave, besides rows after the checkpoint: a torn last line.
        {
            QFile f(legs);
            QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Append));
            f.write("1,2,3,for");
        }
        const QByteArray keptPrefix =
            fileBytes(legs).left(readLegsCsvPrefix(legs, checkpoint.csvRows).bytes);
        QCOMPARE(csvRowsIn(keptPrefix), checkpoint.csvRows);

        // The checkpoint's tables, restored independently of the window.
        GridExecutor reference(rigResumeMaze(), rigResumeConfig(), 1);
        restoreCheckpoint(reference, checkpoint.executor, "checkpoint");
        QVERIFY(reference.ticks() > 0);
        QVERIFY(!reference.finished());

        // 3. `--resume SESSION` in a new window: the window goes to the rig, and its first picture
        // of the resumed trial is the checkpoint's, robot by robot.
        GuiOptions o = windowOptions(dir);
        o.resume = dir;
        MainWindow window(o, rigResumeMaze(), QString());
        QSignalSpy resumed(&rigOf(window), &RigBackend::sessionResumed);
        TeamSnapshotPtr first;
        connect(&rigOf(window), &RigBackend::snapshotReady, this, [&](TeamSnapshotPtr s) {
            if (!resumed.isEmpty() && !first) first = std::move(s);
        });
        QTRY_COMPARE_WITH_TIMEOUT(resumed.count(), 1, 10000);
        QCOMPARE(resumed.first().at(1).toInt(), 1);
        QCOMPARE(resumed.first().at(2).value<long>(), reference.ticks());
        QVERIFY(window.session().traits().sessionKind == coopdyna::SessionKind::Rig);
        QCOMPARE(window.sessionDirectory(), dir);
        QCOMPARE(window.controls()->config().seed, rigResumeConfig().seed);
        QTRY_VERIFY_WITH_TIMEOUT(first != nullptr, 5000);
        QVERIFY(first->rig);
        QCOMPARE(first->tick, reference.ticks());
        QCOMPARE(first->robots.size(), reference.robots().size());
        const int cells = reference.maze().shape().cellCount();
        std::map<int, int> checkpointTrial; // robot (1-based) -> its trial at the checkpoint
        for (std::size_t r = 0; r < first->robots.size(); ++r) {
            const RobotSnapshot& shown = first->robots[r];
            const RobotRun& run = reference.robots()[r];
            QCOMPARE(shown.position, run.agent.position());
            QCOMPARE(shown.trial, run.trial);
            checkpointTrial[int(r) + 1] = run.trial;
            QCOMPARE(shown.evaluation[0], run.agent.evaluation(Leg::Forward));
            QCOMPARE(shown.evaluation[1], run.agent.evaluation(Leg::Back));
            for (int i = 0; i < cells; ++i) {
                const std::optional<Action> a = run.agent.policy().arrow(i);
                QCOMPARE(shown.arrows[static_cast<std::size_t>(i)],
                         a ? static_cast<std::int8_t>(index(*a)) : kNoArrow);
            }
            // The simulated robot stands at the centre of its checkpoint cell.
            QVERIFY(shown.groundPose.has_value());
            const GroundPose centre = cellCentre(run.agent.position(), reference.maze().cellSide());
            QVERIFY(std::abs(shown.groundPose->x - centre.x) < 1e-9 &&
                    std::abs(shown.groundPose->y - centre.y) < 1e-9);
        }
        QTRY_COMPARE_WITH_TIMEOUT(rigOf(window).state(), EngineState::Finished, 120000);

        // 4. legs.csv: the kept rows byte for byte, the torn tail gone, every row parses, no leg
        // twice, the new rows continue each robot's trials, and every trial's every leg is there
        // once.
        const QByteArray resumedCsv = fileBytes(legs);
        QVERIFY(resumedCsv.startsWith(keptPrefix));
        QVERIFY(!resumedCsv.contains("for\n") && resumedCsv.endsWith('\n'));
        const LegsCsvPrefix all =
            readLegsCsvPrefix(legs, csvRowsIn(resumedCsv)); // throws on a bad row
        std::set<std::tuple<int, int, int>> seen;
        for (std::size_t i = 0; i < all.legs.size(); ++i) {
            const LegRecord& leg = all.legs[i];
            QCOMPARE(leg.run, 1);
            QVERIFY2(seen.insert({leg.robot, leg.trial, int(leg.leg)}).second,
                     "a leg recorded twice");
            if (long(i) >= checkpoint.csvRows) QVERIFY(leg.trial >= checkpointTrial[leg.robot]);
        }
        QVERIFY(long(all.legs.size()) > checkpoint.csvRows);
        QCOMPARE(int(seen.size()), rigResumeConfig().robots * rigResumeConfig().trials * 2);
        QVERIFY(fileBytes(QDir(dir).filePath(QStringLiteral("events.log")))
                    .contains("resumed on the simulated rig"));
        // The end of the run is a consistency point: the last checkpoint counts every row.
        QCOMPARE(loadExperimentCheckpoint(checkpointPath).csvRows, csvRowsIn(resumedCsv));
        // recording.log: the killed run and its resumed continuation (from its restore point)
        // re-derived decision by decision, the resumed one to the end.
        rigOf(window).flushRecording();
        const testing::RecordingCheck whole = testing::verifySession(dir);
        QVERIFY2(whole.problem.isEmpty(), qPrintable(whole.problem));
        QCOMPARE(whole.runs, 2);
        QVERIFY(whole.decisions > killed.decisions);
    }

    void aGridSessionIsRefusedByTheRigAndARigSessionByTheGridNamingTheFile() {
        // A rig session (a whole short run) and a grid session, recorded by the window.
        const QString rigDir = tmp_.filePath(QStringLiteral("rig-session"));
        const QString gridDir = tmp_.filePath(QStringLiteral("grid-session"));
        {
            MainWindow window(windowOptions(rigDir), rigResumeMaze(), QString());
            window.controls()->setConfig(rigResumeConfig());
            window.startOrResume();
            QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(sessionCheckpointPath(rigDir)), 10000);
            // The start's checkpoint is written before the worker says it runs: a stop before the
            // window knows is refused ("Nothing to stop"), so wait for the state (1 in 3 failed).
            QTRY_COMPARE_WITH_TIMEOUT(rigOf(window).state(), EngineState::Running, 10000);
            window.stop();
            QTRY_COMPARE_WITH_TIMEOUT(rigOf(window).state(), EngineState::Stopped, 5000);
        }
        {
            GuiOptions o = windowOptions(gridDir);
            o.grid = true;
            o.speed = 0;
            MainWindow window(o, rigResumeMaze(), QString());
            window.controls()->setConfig(rigResumeConfig());
            window.startOrResume();
            QTRY_COMPARE_WITH_TIMEOUT(gridOf(window).state(), EngineState::Finished, 20000);
        }
        QCOMPARE(sessionCheckpointKind(rigDir), std::optional<SessionKind>(SessionKind::Rig));
        QCOMPARE(sessionCheckpointKind(gridDir), std::optional<SessionKind>(SessionKind::Grid));

        const auto snapshotOf = [](const QString& d) {
            QStringList out;
            for (const QString& f : QDir(d).entryList(QDir::Files))
                out << f + '\n' + QString::fromUtf8(fileBytes(QDir(d).filePath(f)));
            return out;
        };
        const QStringList rigBefore = snapshotOf(rigDir), gridBefore = snapshotOf(gridDir);
        MainWindow window(windowOptions(tmp_.filePath(QStringLiteral("elsewhere"))),
                          rigResumeMaze(), QString());
        // The rig's resume, offered the grid session.
        QSignalSpy rigErrors(&rigOf(window), &RigBackend::errorOccurred);
        QSignalSpy rigResumed(&rigOf(window), &RigBackend::sessionResumed);
        rigOf(window).resumeSession(gridDir);
        QTRY_VERIFY_WITH_TIMEOUT(!rigErrors.isEmpty(), 5000);
        const QString rigMessage = rigErrors.last().at(1).toString();
        QVERIFY2(rigMessage.contains(sessionCheckpointPath(gridDir) +
                                     ":2:9: the checkpoint of a grid-executor session"),
                 qPrintable(rigMessage));
        // The grid's resume, offered the rig session.
        QSignalSpy gridErrors(&gridOf(window), &GridBackend::errorOccurred);
        QSignalSpy gridResumed(&gridOf(window), &GridBackend::sessionResumed);
        gridOf(window).resumeSession(rigDir);
        QTRY_VERIFY_WITH_TIMEOUT(!gridErrors.isEmpty(), 5000);
        const QString gridMessage = gridErrors.last().at(1).toString();
        QVERIFY2(gridMessage.contains(sessionCheckpointPath(rigDir) +
                                      ":2:9: the checkpoint of a rig session"),
                 qPrintable(gridMessage));
        QTest::qWait(100);
        QCOMPARE(rigResumed.count(), 0);
        QCOMPARE(gridResumed.count(), 0);
        QCOMPARE(snapshotOf(rigDir), rigBefore);
        QCOMPARE(snapshotOf(gridDir), gridBefore);
        // The window itself routes each to its own runner: the rig session resumes on the rig.
        QSignalSpy resumedOnRig(&rigOf(window), &RigBackend::sessionResumed);
        window.resumeSession(rigDir);
        QTRY_COMPARE_WITH_TIMEOUT(resumedOnRig.count(), 1, 5000);
        QVERIFY(window.session().traits().sessionKind == coopdyna::SessionKind::Rig);
        window.stop();
    }

    // The hardware path (coopdyna-robotsim's pty radio and MJPEG camera): a robot that is not in
    // its checkpoint cell when a session resumes is never driven; the banner says where it must go.
    void aHardwareResumeHoldsTheRobotsUntilTheyStandInTheirCheckpointCells() {
        const QString maze = QStringLiteral(COOPDYNA_MAZE_DIR "/paper-two-robots.maze");
        const QString calibration = tmp_.filePath(QStringLiteral("hw-cal.json"));
        const QString dir = tmp_.filePath(QStringLiteral("hardware-session"));
        QProcess sim;
        GuiOptions o = windowOptions(dir);
        o.rig = QStringLiteral("hardware");
        o.calibration = calibration;
        // robotsim with its robot at home; its pty and camera URL are new each time.
        const auto startSim = [&]() -> bool {
            sim.start(QStringLiteral(COOPDYNA_ROBOTSIM),
                      {"--maze", maze, "--robots", "1", "--http-port", "0", "--write-calibration",
                       calibration, "--exit-with-parent"});
            const auto serial = robotsimLine(sim, 5000);
            const auto camera = robotsimLine(sim, 5000);
            if (!serial || !serial->startsWith("serial: ") || !camera ||
                !camera->startsWith("camera: "))
                return false;
            o.serial = serial->mid(8);
            o.camera = camera->mid(8);
            return true;
        };
        QVERIFY2(startSim(), qPrintable(sim.readAllStandardError()));
        QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(calibration), 5000);
        const MazeLoad load = loadMazeFile(maze);
        QVERIFY(load.maze);
        const double side = load.maze->cellSide();
        const auto trackedCell = [](MainWindow& w, double cellSide) -> std::optional<Cell> {
            const TeamSnapshotPtr t = w.arenaView()->team();
            if (!t || !t->rig || t->robots.size() != 1 || !t->robots[0].groundPose)
                return std::nullopt;
            return cellAtGround(t->robots[0].groundPose->x, t->robots[0].groundPose->y, cellSide);
        };
        Cell home;
        ExperimentConfig c;
        // The robot's cell and the decisions in the session's checkpoint, once there is one.
        const auto checkpointed = [&]() -> std::optional<std::pair<Cell, long>> {
            try {
                const ExperimentCheckpoint cp =
                    loadExperimentCheckpoint(sessionCheckpointPath(dir));
                GridExecutor team(*load.maze, c, 1);
                restoreCheckpoint(team, cp.executor, "checkpoint");
                return std::pair{team.robots()[0].agent.position(), team.ticks()};
            } catch (const std::exception&) {
                return std::nullopt;
            }
        };
        {
            MainWindow window(o, *load.maze, maze);
            c = window.controls()->config();
            c.mode = ExperimentMode::Symmetric;
            c.robots = 1;
            window.controls()->setConfig(c);
            window.startOrResume();
            QTRY_COMPARE_WITH_TIMEOUT(rigOf(window).state(), EngineState::Running, 5000);
            // Checkpoints follow the decisions (issue 27): E-STOPped once one has the robot out
            // of its home.
            home = GridExecutor(*load.maze, c, 1).robots()[0].agent.position();
            QTRY_VERIFY_WITH_TIMEOUT(checkpointed() && checkpointed()->first != home, 30000);
            window.emergencyStop();
        }
        QVERIFY(checkpointed());
        const auto [checkpointCell, checkpointTicks] = *checkpointed();
        QVERIFY(checkpointCell != home);
        QCOMPARE(sessionCheckpointKind(dir), std::optional<SessionKind>(SessionKind::Rig));
        const QByteArray checkpointBytes = fileBytes(sessionCheckpointPath(dir));
        // robotsim starts again with its robot at home: not where the checkpoint has it.
        sim.terminate();
        if (!sim.waitForFinished(3000)) sim.kill();
        sim.waitForFinished(3000);
        QVERIFY2(startSim(), qPrintable(sim.readAllStandardError()));

        o.resume = dir;
        MainWindow window(o, *load.maze, maze);
        QSignalSpy resumed(&rigOf(window), &RigBackend::sessionResumed);
        QTRY_COMPARE_WITH_TIMEOUT(resumed.count(), 1, 10000);
        QCOMPARE(rigOf(window).state(), EngineState::Running);
        QVERIFY(window.session().traits().sessionKind == coopdyna::SessionKind::Rig);
        QTRY_VERIFY_WITH_TIMEOUT(trackedCell(window, side).has_value(), 15000);
        const Cell where = *trackedCell(window, side);
        QVERIFY(where != checkpointCell);
        const QString expected = QStringLiteral("robot 1 is in (%1, %2); place it in (%3, %4)")
                                     .arg(where.row)
                                     .arg(where.col)
                                     .arg(checkpointCell.row)
                                     .arg(checkpointCell.col);
        QTRY_VERIFY2_WITH_TIMEOUT(window.banner()->text().contains(expected),
                                  qPrintable(window.banner()->text()), 10000);
        // Held: a second of control cycles, only stop; no decision; the checkpoint stands.
        for (int i = 0; i < 10; ++i) {
            QTest::qWait(100);
            const TeamSnapshotPtr t = window.arenaView()->team();
            QVERIFY(t && t->robots.size() == 1);
            QCOMPARE(t->robots[0].lastCommand, std::string("stop"));
            QVERIFY(t->holds(RunCause::Placement));
            QCOMPARE(t->tick, checkpointTicks);
        }
        QCOMPARE(fileBytes(sessionCheckpointPath(dir)), checkpointBytes);
        window.stop();
        sim.terminate();
        if (!sim.waitForFinished(3000)) sim.kill();
        sim.waitForFinished(3000);
    }
};

QTEST_MAIN(RigSessionResumeTest)
#include "RigSessionResumeTest.moc"
