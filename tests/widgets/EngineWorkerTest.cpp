// The engine on its own thread: commands reach it, snapshots come back, E-STOP reaches the path a
// radio connects to, a finished trial is in the session folder (written on the recorder thread),
// and a stopped run resumes to the uninterrupted run's bytes.
#include "GridBackend.h"
#include "files/ExperimentCheckpointFile.h"
#include "files/MazeFile.h"
#include "files/SessionEventLog.h"
#include "files/SessionRecorder.h"
#include "files/SessionResume.h"
#include "grid/MazeFormat.h"
#include "support/FileBytes.h"
#include "support/RecordingVerify.h"

#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>

using namespace coopdyna;
using coopdyna::testing::fileBytes;

namespace {

Maze loadMaze(const char* name) {
    const MazeLoad load =
        loadMazeFile(QStringLiteral(COOPDYNA_MAZE_DIR "/") + QString::fromLatin1(name));
    if (!load.maze) qFatal("%s", load.error.c_str());
    return *load.maze;
}

TrialSetup paperSetup(const QString& recordDir = {}) {
    TrialSetup s;
    s.maze = loadMaze("paper-two-robots.maze");
    s.config.mode = ExperimentMode::Cooperative;
    s.config.robots = 2;
    s.config.trials = 3;
    s.config.params.planningSteps = 20;
    s.config.seed = 7;
    s.recordDirectory = recordDir;
    return s;
}

// Waits until the spy's last state is `state`.
bool waitForState(QSignalSpy& spy, EngineState state, int timeoutMs = 10000) {
    auto last = [&] { return !spy.isEmpty() && spy.last().at(0).value<EngineState>() == state; };
    return last() || QTest::qWaitFor(last, timeoutMs);
}

void appendBytes(const QString& path, const QByteArray& bytes) {
    QFile f(path);
    if (f.open(QIODevice::WriteOnly | QIODevice::Append)) f.write(bytes);
}

// Stands in for the radio facade of the rig: it counts the stop requests it receives.
class RadioStopProbe : public QObject {
public:
    int stops = 0;
    void stopAll() { ++stops; }
};

} // namespace

class EngineWorkerTest : public QObject {
    Q_OBJECT

private slots:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void startPauseStepStopReachTheEngine() {
        GridBackend engine;
        QSignalSpy states(&engine, &GridBackend::stateChanged);
        QSignalSpy snapshots(&engine, &GridBackend::snapshotReady);
        engine.setTicksPerSecond(200);
        engine.setSetup(paperSetup());
        engine.start();
        QVERIFY(waitForState(states, EngineState::Running));
        QVERIFY(QTest::qWaitFor([&] { return snapshots.count() >= 2; }, 5000));
        engine.pause();
        QVERIFY(waitForState(states, EngineState::Paused));
        QTest::qWait(30);
        snapshots.clear();
        engine.step();
        QVERIFY(snapshots.wait(5000));
        const long after = snapshots.last().at(0).value<TeamSnapshotPtr>()->tick;
        snapshots.clear();
        engine.step();
        QVERIFY(snapshots.wait(5000));
        const TeamSnapshotPtr snap = snapshots.last().at(0).value<TeamSnapshotPtr>();
        QCOMPARE(snap->tick, after + 1); // a step is exactly one tick
        QCOMPARE(snap->state, EngineState::Paused);
        QCOMPARE(snap->robots.size(), std::size_t(2));
        QCOMPARE(snap->robots[0].arrows.size(), std::size_t(snap->maze.shape().cellCount()));
        engine.start(); // resumes the same run
        QVERIFY(waitForState(states, EngineState::Running));
        engine.stop();
        QVERIFY(waitForState(states, EngineState::Stopped));
        QCOMPARE(engine.state(), EngineState::Stopped);
    }

    void emergencyStopReachesTheRadioPathAndStopsTheRun() {
        GridBackend engine;
        RadioStopProbe radio;
        connect(&engine, &GridBackend::emergencyStopRequested, &radio, &RadioStopProbe::stopAll);
        QSignalSpy states(&engine, &GridBackend::stateChanged);
        QSignalSpy snapshots(&engine, &GridBackend::snapshotReady);
        engine.setTicksPerSecond(0); // as fast as possible: the worker is busy when E-STOP comes
        TrialSetup setup = paperSetup();
        setup.config.trials = 1000;
        engine.setSetup(setup);
        engine.start();
        QVERIFY(waitForState(states, EngineState::Running));
        QVERIFY(snapshots.wait(5000));
        engine.emergencyStop();
        QCOMPARE(radio.stops, 1); // synchronous: the radio does not wait for the engine
        QVERIFY(waitForState(states, EngineState::EmergencyStopped, 2000));
        // Nothing runs after the E-STOP: the tick count stays put.
        QTest::qWait(50);
        const long tick = snapshots.last().at(0).value<TeamSnapshotPtr>()->tick;
        QTest::qWait(200);
        QCOMPARE(snapshots.last().at(0).value<TeamSnapshotPtr>()->tick, tick);
        QCOMPARE(snapshots.last().at(0).value<TeamSnapshotPtr>()->state,
                 EngineState::EmergencyStopped);
    }

    void snapshotsComeAtMostThirtyTimesASecond() {
        GridBackend engine;
        QSignalSpy states(&engine, &GridBackend::stateChanged);
        QSignalSpy snapshots(&engine, &GridBackend::snapshotReady);
        engine.setTicksPerSecond(0);
        TrialSetup setup = paperSetup();
        setup.config.trials = 1000000;
        engine.setSetup(setup);
        engine.start();
        QVERIFY(waitForState(states, EngineState::Running));
        QTest::qWait(1000);
        engine.stop();
        QVERIFY(waitForState(states, EngineState::Stopped));
        // 30 per second while running, plus one for each state change.
        QVERIFY2(snapshots.count() <= 34, qPrintable(QString::number(snapshots.count())));
        QVERIFY(snapshots.count() >= 5);
    }

    void aSetupThatCannotRunIsRefusedWithItsReason() {
        GridBackend engine;
        QSignalSpy states(&engine, &GridBackend::stateChanged);
        QSignalSpy errors(&engine, &GridBackend::errorOccurred);
        TrialSetup setup = paperSetup();
        // Wall the goal in.
        const Cell g = setup.maze.goal();
        for (Action a : kAllActions)
            if (setup.maze.contains(neighbour(g, a))) setup.maze.setObstacle(neighbour(g, a), true);
        engine.setSetup(setup);
        engine.start();
        QVERIFY(errors.wait(5000));
        QVERIFY(errors.last().at(0).value<RunCause>() == RunCause::Setup);
        QVERIFY(errors.last().at(1).toString().contains(QStringLiteral("cannot reach the goal")));
        QTest::qWait(50);
        QVERIFY(states.isEmpty());
        QCOMPARE(engine.state(), EngineState::Idle);
    }

    void aSessionFolderHoldsTheRowsOfAFinishedTrial() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const QString dir = tmp.filePath(QStringLiteral("session"));
        GridBackend engine;
        QSignalSpy states(&engine, &GridBackend::stateChanged);
        QSignalSpy legs(&engine, &GridBackend::legEnded);
        engine.setTicksPerSecond(0);
        TrialSetup setup = paperSetup(dir);
        setup.config.trials = 2;
        engine.setSetup(setup);
        engine.start();
        QVERIFY(waitForState(states, EngineState::Finished, 20000));
        QTRY_COMPARE(legs.count(), 2 * 2 * 2); // robots x trials x (forward, back)

        QFile csv(QDir(dir).filePath(QStringLiteral("legs.csv")));
        QVERIFY(csv.open(QIODevice::ReadOnly | QIODevice::Text));
        const QStringList lines = QString::fromUtf8(csv.readAll()).split('\n', Qt::SkipEmptyParts);
        QCOMPARE(lines.front(), QString::fromLatin1(SessionRecorder::kLegsHeader));
        QCOMPARE(lines.size(), 1 + legs.count());
        for (int i = 0; i < legs.count(); ++i) {
            const LegRecord leg = legs.at(i).at(0).value<LegRecord>();
            const QString expected = QStringLiteral("%1,%2,%3,%4,%5,%6,%7")
                                         .arg(leg.run)
                                         .arg(leg.robot)
                                         .arg(leg.trial)
                                         .arg(QString::fromLatin1(legName(leg.leg)))
                                         .arg(leg.steps)
                                         .arg(leg.deadlocks)
                                         .arg(leg.forced);
            QCOMPARE(lines.at(i + 1), expected);
            QVERIFY(leg.steps > 0);
        }
        const MazeLoad maze = loadMazeFile(QDir(dir).filePath(QStringLiteral("run-1.maze")));
        QVERIFY(maze.maze.has_value());
        QCOMPARE(formatMaze(*maze.maze), formatMaze(setup.maze));
        QFile params(QDir(dir).filePath(QStringLiteral("run-1-parameters.json")));
        QVERIFY(params.open(QIODevice::ReadOnly));
        const QJsonObject json = QJsonDocument::fromJson(params.readAll()).object();
        QCOMPARE(json.value("robots").toInt(), 2);
        QCOMPARE(json.value("seed").toString(), QStringLiteral("7"));
        QCOMPARE(json.value("planning-steps").toInt(), 20);
        QFile events(QDir(dir).filePath(QStringLiteral("events.log")));
        QVERIFY(events.open(QIODevice::ReadOnly));
        const QString log = QString::fromUtf8(events.readAll());
        QVERIFY(log.contains(QStringLiteral("run 1 started")));
        QVERIFY(log.contains(QStringLiteral("run 1 finished")));
    }

    // events.log names every pause, resume and stop by its typed cause (files/SessionEventLog.h):
    // the recorded file parses line by line into the run's history, with the tick of each.
    void theEventLogNamesEachPauseResumeAndStopByItsCause() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const QString dir = tmp.filePath(QStringLiteral("session"));
        GridBackend engine;
        QSignalSpy states(&engine, &GridBackend::stateChanged);
        engine.setTicksPerSecond(300);
        TrialSetup setup = paperSetup(dir);
        setup.config.trials = 2;
        engine.setSetup(setup);
        engine.start();
        QVERIFY(waitForState(states, EngineState::Running));
        engine.pause();
        QVERIFY(waitForState(states, EngineState::Paused));
        engine.start();
        QVERIFY(waitForState(states, EngineState::Running));
        engine.stop();
        QVERIFY(waitForState(states, EngineState::Stopped));
        engine.start(); // run 2
        QVERIFY(waitForState(states, EngineState::Running));
        engine.emergencyStop(); // latched: run 2 is held
        QVERIFY(waitForState(states, EngineState::EmergencyStopped));
        engine.start(); // nothing: a latched E-STOP is released only
        engine.setTicksPerSecond(0);
        engine.releaseEmergencyStop(); // run 2 goes on, to its end
        QVERIFY(waitForState(states, EngineState::Finished, 20000));

        const std::vector<SessionEventLine> lines =
            loadSessionEvents(QDir(dir).filePath(QStringLiteral("events.log")));
        using T = SessionEventType;
        const std::vector<std::pair<T, std::optional<RunCause>>> expected = {
            {T::Started, std::nullopt},
            {T::Paused, RunCause::OperatorPause},
            {T::Resumed, RunCause::OperatorPause},
            {T::Stopped, RunCause::OperatorStop},
            {T::Started, std::nullopt},
            {T::Paused, RunCause::EmergencyStop},
            {T::Resumed, RunCause::EmergencyStop},
            {T::Finished, RunCause::Finished}};
        QCOMPARE(lines.size(), expected.size());
        for (std::size_t i = 0; i < lines.size(); ++i) {
            const SessionEvent& e = lines[i].event;
            QVERIFY2(
                e.type == expected[i].first && e.cause == expected[i].second,
                qPrintable(QStringLiteral("line %1: %2").arg(i + 1).arg(formatSessionEvent(e))));
            if (i > 0) QVERIFY(lines[i].time >= lines[i - 1].time);
        }
        QCOMPARE(lines[0].event.field("run"), QStringLiteral("1"));
        QCOMPARE(lines[0].event.field("robots"), QStringLiteral("2"));
        QCOMPARE(lines[0].event.field("seed"), QStringLiteral("7"));
        QCOMPARE(lines[4].event.field("run"), QStringLiteral("2"));
        QCOMPARE(lines[7].event.field("run"), QStringLiteral("2")); // the run the E-STOP held
        QCOMPARE(lines[6].event.field("tick"), lines[5].event.field("tick"));
        // The pause and its resume at the same tick; the stop later; each says it in words too.
        bool ok = false;
        const long paused = lines[1].event.field("tick").toLong(&ok);
        QVERIFY(ok && paused > 0);
        QCOMPARE(lines[2].event.field("tick").toLong(), paused);
        QVERIFY(lines[3].event.field("tick").toLong() >= paused);
        QCOMPARE(lines[1].event.text, QStringLiteral("paused at tick %1").arg(paused));
        QVERIFY(lines[5].event.text.startsWith(QStringLiteral("E-STOP at tick ")));
    }

    void aRecordingFailureIsReportedOnceAndTheRunGoesOn() {
        QTemporaryDir tmp;
        const QString blocker = tmp.filePath(QStringLiteral("a-file"));
        QFile file(blocker);
        QVERIFY(file.open(QIODevice::WriteOnly));
        file.close();
        GridBackend engine;
        QSignalSpy states(&engine, &GridBackend::stateChanged);
        QSignalSpy errors(&engine, &GridBackend::errorOccurred);
        QSignalSpy legs(&engine, &GridBackend::legEnded);
        engine.setTicksPerSecond(0);
        TrialSetup setup =
            paperSetup(blocker + QStringLiteral("/session")); // a folder inside a file
        setup.config.trials = 2;
        engine.setSetup(setup);
        engine.start();
        QVERIFY(waitForState(states, EngineState::Finished, 20000));
        QTRY_COMPARE(legs.count(), 8);
        QCOMPARE(errors.count(), 1);
        QVERIFY(errors.at(0).at(0).value<RunCause>() == RunCause::Recording);
        QVERIFY(errors.at(0).at(1).toString().contains(blocker));
    }

    // The grid's session files are written on the recorder thread, the checkpoint texts made on the
    // engine thread (the start's on the recorder, from a fresh executor); a run stopped, left with
    // what a kill leaves (a torn row) and resumed by a new engine ends byte-identical to the
    // uninterrupted run.
    void gridRecordingIsOnTheRecorderThreadAndAStoppedRunResumesByteIdentical() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        TrialSetup setup = paperSetup(tmp.filePath(QStringLiteral("whole")));
        setup.config.trials = 6;
        const auto legsOf = [&tmp](const char* session) {
            return fileBytes(QDir(tmp.filePath(QString::fromLatin1(session)))
                                 .filePath(QStringLiteral("legs.csv")));
        };
        {
            GridBackend engine;
            QSignalSpy states(&engine, &GridBackend::stateChanged);
            engine.setTicksPerSecond(0);
            engine.setSetup(setup);
            engine.start();
            QVERIFY(waitForState(states, EngineState::Finished, 30000));
        }
        const QString dir = tmp.filePath(QStringLiteral("stopped"));
        setup.recordDirectory = dir;
        {
            GridBackend engine;
            QSignalSpy states(&engine, &GridBackend::stateChanged);
            QSignalSpy legs(&engine, &GridBackend::legEnded);
            engine.setTicksPerSecond(400);
            engine.setSetup(setup);
            engine.start();
            QVERIFY(QTest::qWaitFor([&] { return legs.count() >= 5; }, 20000));
            engine.stop();
            QVERIFY(waitForState(states, EngineState::Stopped));
            QCOMPARE(engine.recordingThreads(), QStringList{QStringLiteral("recorder")});
            const QStringList made = engine.checkpointTextThreads();
            QVERIFY2(made.size() >= 2, qPrintable(made.join(',')));
            QCOMPARE(made.front(), QStringLiteral("recorder")); // the start's
            for (qsizetype i = 1; i < made.size(); ++i)
                QCOMPARE(made.at(i), QStringLiteral("engine"));
            // Stopped means written: the stop's checkpoint counts every row in legs.csv.
            const ExperimentCheckpoint cp = loadExperimentCheckpoint(sessionCheckpointPath(dir));
            QCOMPARE(cp.csvRows, long(legsOf("stopped").count('\n')) - 1);
            QVERIFY(cp.csvRows >= 5);
        }
        appendBytes(QDir(dir).filePath(QStringLiteral("legs.csv")),
                    "1,2,3,forw"); // a kill's torn row
        GridBackend engine;
        QSignalSpy states(&engine, &GridBackend::stateChanged);
        QSignalSpy resumed(&engine, &GridBackend::sessionResumed);
        engine.setTicksPerSecond(0);
        engine.resumeSession(dir);
        QVERIFY(waitForState(states, EngineState::Finished, 30000));
        QCOMPARE(resumed.count(), 1);
        QCOMPARE(legsOf("stopped"), legsOf("whole"));
        QCOMPARE(engine.recordingThreads(), QStringList{QStringLiteral("recorder")});
        // recording.log (issue 30): both sessions re-derived decision by decision, the resumed
        // one from the checkpoint it was resumed at; the same decisions in both.
        const testing::RecordingCheck whole = testing::verifySession(tmp.filePath("whole"));
        QVERIFY2(whole.problem.isEmpty(), qPrintable(whole.problem));
        QCOMPARE(whole.runs, 1);
        QVERIFY(whole.decisions > 100);
        QVERIFY(whole.checkpoints >= 1);
        const testing::RecordingCheck resumedRun = testing::verifySession(dir);
        QVERIFY2(resumedRun.problem.isEmpty(), qPrintable(resumedRun.problem));
        QCOMPARE(resumedRun.runs, 2); // the stopped run and its resumed continuation
        QVERIFY(resumedRun.decisions >= whole.decisions);
    }
};

QTEST_MAIN(EngineWorkerTest)
#include "EngineWorkerTest.moc"
