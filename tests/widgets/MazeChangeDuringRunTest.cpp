// The world changes while the team learns (issue 29) on the grid executor's engine thread: an edit
// takes effect at the next tick or when the team begins its next trial, is refused where a robot
// stands (naming it, changing nothing), is one events.log line with its cells, and a session
// killed after it resumes to the uninterrupted run's legs.csv, byte for byte, whether the change
// is in the checkpoint or after it (replayed from events.log).
#include "GridBackend.h"
#include "files/ExperimentCheckpointFile.h"
#include "files/MazeChangeEvent.h"
#include "files/MazeFile.h"
#include "files/SessionEventLog.h"
#include "files/SessionResume.h"
#include "support/FileBytes.h"

#include <QDir>
#include <QFile>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>

using namespace coopdyna;
using coopdyna::testing::fileBytes;

namespace {

Maze paperMaze() {
    const MazeLoad load = loadMazeFile(QStringLiteral(COOPDYNA_MAZE_DIR "/paper-two-robots.maze"));
    if (!load.maze) qFatal("%s", load.error.c_str());
    return *load.maze;
}

// (2, 6) blocked, (3, 3) freed: far from both homes (at least 8 steps), every way kept open.
Maze changedPaperMaze() {
    Maze m = paperMaze();
    m.setObstacle({2, 6}, true);
    m.setObstacle({3, 3}, false);
    return m;
}

// The shortest leg of this maze is 11 steps: within the first 10 ticks no leg ends, so no
// checkpoint is made after the start's (EngineWorker checkpoints after a tick that ended a leg).
constexpr int kChangeTick = 5;

TrialSetup setupIn(const QString& dir) {
    TrialSetup s;
    s.maze = paperMaze();
    s.config.mode = ExperimentMode::Cooperative;
    s.config.robots = 2;
    s.config.trials = 4;
    s.config.params.planningSteps = 20;
    s.config.seed = 11;
    s.recordDirectory = dir;
    return s;
}

bool waitForState(QSignalSpy& spy, EngineState state, int timeoutMs = 30000) {
    auto last = [&] { return !spy.isEmpty() && spy.last().at(0).value<EngineState>() == state; };
    return last() || QTest::qWaitFor(last, timeoutMs);
}

// Steps the paused engine until the newest snapshot's tick is `tick`.
bool stepTo(GridBackend& engine, QSignalSpy& snapshots, long tick) {
    const auto now = [&] {
        return snapshots.isEmpty() ? -1L : snapshots.last().at(0).value<TeamSnapshotPtr>()->tick;
    };
    while (now() < tick) {
        const long before = now();
        engine.step();
        if (!QTest::qWaitFor([&] { return now() > before; }, 5000)) return false;
    }
    return now() == tick;
}

std::vector<SessionEventLine> changesIn(const QString& dir) {
    std::vector<SessionEventLine> changes;
    for (const SessionEventLine& l : loadSessionEvents(QDir(dir).filePath("events.log")))
        if (l.event.type == SessionEventType::MazeChanged) changes.push_back(l);
    return changes;
}

void copyFolder(const QString& from, const QString& to) {
    QDir().mkpath(to);
    for (const QString& f : QDir(from).entryList(QDir::Files))
        QFile::copy(QDir(from).filePath(f), QDir(to).filePath(f));
}

} // namespace

class MazeChangeDuringRunTest : public QObject {
    Q_OBJECT

private slots:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void anEditTakesEffectAtTheNextTickAndIsRecordedWithItsCells() {
        QTemporaryDir tmp;
        const QString dir = tmp.filePath("s");
        GridBackend engine;
        QSignalSpy snapshots(&engine, &GridBackend::snapshotReady);
        QSignalSpy applied(&engine, &GridBackend::mazeChangeApplied);
        engine.setSetup(setupIn(dir));
        QVERIFY(stepTo(engine, snapshots, kChangeTick));
        engine.changeMaze({changedPaperMaze(), MazeChangeTiming::NextDecision});
        QVERIFY(stepTo(engine, snapshots, kChangeTick + 1));
        QCOMPARE(applied.count(), 1);
        QCOMPARE(applied.at(0).at(0).toLongLong(), kChangeTick);
        QVERIFY2(applied.at(0).at(1).toString().contains("(2, 6) blocked"),
                 qPrintable(applied.at(0).at(1).toString()));
        QVERIFY(snapshots.last().at(0).value<TeamSnapshotPtr>()->maze == changedPaperMaze());
        engine.flushRecording();
        const std::vector<SessionEventLine> lines = changesIn(dir);
        QCOMPARE(lines.size(), std::size_t(1));
        const SessionEvent& e = lines.front().event;
        QCOMPARE(e.field("tick"), QString::number(kChangeTick));
        QCOMPARE(e.field("blocked"), QStringLiteral("2,6"));
        QCOMPARE(e.field("freed"), QStringLiteral("3,3"));
        QCOMPARE(e.field("goal"), QStringLiteral("_"));
        QCOMPARE(e.field("when"), QStringLiteral("next-decision"));
    }

    void anEditOnARobotsCellIsRefusedNamingTheRobotAndChangesNothing() {
        GridBackend engine;
        QSignalSpy snapshots(&engine, &GridBackend::snapshotReady);
        QSignalSpy refused(&engine, &GridBackend::mazeChangeRefused);
        QSignalSpy applied(&engine, &GridBackend::mazeChangeApplied);
        engine.setSetup(setupIn({}));
        QVERIFY(stepTo(engine, snapshots, 2));
        const TeamSnapshotPtr before = snapshots.last().at(0).value<TeamSnapshotPtr>();
        Maze onRobot = paperMaze();
        onRobot.setObstacle(before->robots[1].position, true);
        engine.changeMaze({onRobot, MazeChangeTiming::NextDecision});
        QVERIFY(refused.wait(5000));
        const QString why = refused.at(0).at(0).toString();
        QVERIFY2(why.contains("robot 2 stands on it"), qPrintable(why));
        QVERIFY(refused.at(0).at(1).value<Maze>() == paperMaze()); // the world the run goes on in
        QVERIFY(stepTo(engine, snapshots, 3));
        QVERIFY(snapshots.last().at(0).value<TeamSnapshotPtr>()->maze == paperMaze());
        QCOMPARE(applied.count(), 0);
        // A wall that cuts the goal off is refused too.
        Maze walled = paperMaze();
        for (Cell c : {Cell{3, 7}, Cell{4, 6}, Cell{5, 7}})
            walled.setObstacle(c, true);
        engine.changeMaze({walled, MazeChangeTiming::NextDecision});
        QVERIFY(refused.wait(5000));
        QVERIFY2(refused.at(1).at(0).toString().contains("no way from"),
                 qPrintable(refused.at(1).at(0).toString()));
    }

    void aBetweenTrialsEditWaitsUntilEveryRobotHasEndedItsTrial() {
        GridBackend engine;
        QSignalSpy snapshots(&engine, &GridBackend::snapshotReady);
        QSignalSpy states(&engine, &GridBackend::stateChanged);
        std::vector<LegRecord> legsBefore;
        bool appliedSeen = false;
        long appliedTick = -1;
        connect(&engine, &GridBackend::legEnded, this, [&](const LegRecord& l) {
            if (!appliedSeen) legsBefore.push_back(l);
        });
        connect(&engine, &GridBackend::mazeChangeApplied, this, [&](long tick, const QString&) {
            appliedSeen = true;
            appliedTick = tick;
        });
        engine.setTicksPerSecond(0);
        engine.setSetup(setupIn({}));
        QVERIFY(stepTo(engine, snapshots, kChangeTick));
        engine.changeMaze({changedPaperMaze(), MazeChangeTiming::BetweenTrials});
        engine.start();
        QVERIFY(waitForState(states, EngineState::Finished));
        QVERIFY(appliedSeen);
        // Applied only after both robots ended trial 1 (its back leg), and at the first tick
        // after the slower one did.
        for (int robot : {1, 2}) {
            const bool done = std::any_of(legsBefore.begin(), legsBefore.end(), [&](auto& l) {
                return l.robot == robot && l.trial == 1 && l.leg == Leg::Back;
            });
            QVERIFY2(done, qPrintable(QString("robot %1 had not ended trial 1").arg(robot)));
        }
        QVERIFY(appliedTick > kChangeTick);
    }

    // Killed after the change with only the start's checkpoint on disk: the resumed run applies
    // the change again at its tick from events.log.
    void aKilledSessionResumesByteIdenticalWithTheChangeReplayed() {
        QTemporaryDir tmp;
        const QString whole = tmp.filePath("whole");
        runWhole(whole);
        const QString live = tmp.filePath("live");
        const QString killed = tmp.filePath("killed");
        {
            GridBackend engine;
            QSignalSpy snapshots(&engine, &GridBackend::snapshotReady);
            engine.setSetup(setupIn(live));
            QVERIFY(stepTo(engine, snapshots, kChangeTick));
            engine.changeMaze({changedPaperMaze(), MazeChangeTiming::NextDecision});
            QVERIFY(stepTo(engine, snapshots, kChangeTick + 3));
            engine.flushRecording();
            copyFolder(live, killed); // what a kill -9 leaves on disk now
        }
        QCOMPARE(loadExperimentCheckpoint(sessionCheckpointPath(killed)).csvRows, 0L);
        QString error;
        const std::optional<SessionResume> resume = loadSessionResume(killed, error);
        QVERIFY2(resume, qPrintable(error));
        QCOMPARE(resume->executor->ticks(), 0L);
        QVERIFY(resume->executor->maze() == paperMaze());
        QCOMPARE(resume->mazeChanges.size(), std::size_t(1));
        QCOMPARE(resume->mazeChanges.front().at, long(kChangeTick));
        resumeToEnd(killed);
        QCOMPARE(fileBytes(QDir(killed).filePath("legs.csv")),
                 fileBytes(QDir(whole).filePath("legs.csv")));
        QCOMPARE(changesIn(killed).size(), std::size_t(1)); // replayed, not recorded again
    }

    // Killed after a checkpoint that holds the changed world: the resumed run goes on in it.
    void aKilledSessionResumesByteIdenticalWithTheChangeInItsCheckpoint() {
        QTemporaryDir tmp;
        const QString whole = tmp.filePath("whole");
        runWhole(whole);
        const QString live = tmp.filePath("live");
        const QString killed = tmp.filePath("killed");
        {
            GridBackend engine;
            QSignalSpy snapshots(&engine, &GridBackend::snapshotReady);
            QSignalSpy states(&engine, &GridBackend::stateChanged);
            QSignalSpy legs(&engine, &GridBackend::legEnded);
            engine.setTicksPerSecond(300); // slow enough to pause mid-run
            engine.setSetup(setupIn(live));
            QVERIFY(stepTo(engine, snapshots, kChangeTick));
            engine.changeMaze({changedPaperMaze(), MazeChangeTiming::NextDecision});
            engine.start();
            QVERIFY(QTest::qWaitFor([&] { return legs.count() >= 2; }, 20000));
            engine.pause(); // a checkpoint, after the change
            QVERIFY(waitForState(states, EngineState::Paused));
            engine.flushRecording();
            copyFolder(live, killed);
        }
        QString error;
        const std::optional<SessionResume> resume = loadSessionResume(killed, error);
        QVERIFY2(resume, qPrintable(error));
        QVERIFY(resume->executor->ticks() > kChangeTick);
        QVERIFY(resume->executor->maze() == changedPaperMaze());
        QVERIFY(resume->mazeChanges.empty());
        resumeToEnd(killed);
        QCOMPARE(fileBytes(QDir(killed).filePath("legs.csv")),
                 fileBytes(QDir(whole).filePath("legs.csv")));
    }

private:
    // The uninterrupted run: the same change at the same tick.
    void runWhole(const QString& dir) {
        GridBackend engine;
        QSignalSpy snapshots(&engine, &GridBackend::snapshotReady);
        QSignalSpy states(&engine, &GridBackend::stateChanged);
        engine.setTicksPerSecond(0);
        engine.setSetup(setupIn(dir));
        QVERIFY(stepTo(engine, snapshots, kChangeTick));
        engine.changeMaze({changedPaperMaze(), MazeChangeTiming::NextDecision});
        engine.start();
        QVERIFY(waitForState(states, EngineState::Finished));
        QCOMPARE(changesIn(dir).size(), std::size_t(1));
    }

    void resumeToEnd(const QString& dir) {
        GridBackend engine;
        QSignalSpy states(&engine, &GridBackend::stateChanged);
        QSignalSpy errors(&engine, &GridBackend::errorOccurred);
        engine.setTicksPerSecond(0);
        engine.resumeSession(dir);
        QVERIFY(waitForState(states, EngineState::Finished));
        QCOMPARE(errors.count(), 0);
        engine.flushRecording();
    }
};

QTEST_MAIN(MazeChangeDuringRunTest)
#include "MazeChangeDuringRunTest.moc"
