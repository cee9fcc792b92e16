// The rig session's lifecycle (RigBackend) on a scripted rig behind rig::Rig: a Stop with every
// robot in its cell is checkpointed where the run stopped and resumes there, the checkpoint counts
// the capped legs, a resume's files are read off the UI thread, the start's checkpoint is made off
// it too, and the legs that end between Stop and the stop's last look are recorded.
#include "RigBackend.h"
#include "StationCameraPoseSource.h"
#include "experiment/Checkpoint.h"
#include "files/ExperimentCheckpointFile.h"
#include "files/MazeChangeEvent.h"
#include "files/MazeFile.h"
#include "files/SessionEventLog.h"
#include "files/SessionResume.h"
#include "support/FileBytes.h"
#include "support/TestSettings.h"

#include <QDir>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

using namespace coopdyna;
using coopdyna::testing::fileBytes;

namespace {

Maze corridorMaze() {
    const MazeLoad load = loadMazeFile(QStringLiteral(COOPDYNA_MAZE_DIR "/figure1-4x4.maze"));
    if (!load.maze) qFatal("%s", load.error.c_str());
    return *load.maze;
}

// Legs end after a few decisions, and some reach the step limit (capped).
ExperimentConfig shortLegs() {
    ExperimentConfig c;
    c.mode = ExperimentMode::Cooperative;
    c.robots = 3;
    c.trials = 40;
    c.maxSteps = 50;
    c.params.planningSteps = 2;
    c.seed = 5;
    return c;
}

// A rig whose trial decides when the test says so, every robot in its cell after each decision
// (the team's own ticks: the supervisor's drives never start).
class ScriptedRig : public rig::Rig {
    Q_OBJECT
public:
    std::unique_ptr<rig::RigTrialSupervisor> supervisor;
    long startedAt = -1; // the decision the last trial started at
    // As the hardware rig: the stop's last look comes later (queued), as from the engine thread.
    bool lastLookLater = false;

    QString startTrial(std::unique_ptr<rig::RigTrialSupervisor> s, const CameraGroundMap&,
                       rig::RigTrialRunnerSettings) override {
        supervisor = std::move(s);
        startedAt = supervisor->ticks();
        supervisor->onLegEnded = [this](const LegRecord& leg) { emit legEnded(leg); };
        return {};
    }
    void stopTrial(std::function<void(const rig::RigTrialSupervisor&)> last) override {
        if (!supervisor || !last) return;
        if (!lastLookLater) return last(*supervisor);
        QMetaObject::invokeMethod(
            this, [this, last] { last(*supervisor); }, Qt::QueuedConnection);
    }
    bool trialRunning() const override { return supervisor != nullptr; }
    void setEmergencyStop(bool) override {}
    void setCalibration(const CameraGroundMap&) override {}
    void displayFrameTaken() override {}
    bool linkUp() const override { return true; }
    QString describe() const override { return QStringLiteral("scripted"); }
    bool placesRobots() const override { return true; }
    std::optional<CameraGroundMap> ownCalibration(const Maze& maze) const override {
        return CameraGroundMap(stationCameraHomography(maze));
    }
    // As update() does: the app's hook right before each decision, then the decision.
    void decide(int decisions) {
        for (int i = 0; i < decisions && !supervisor->finished(); ++i) {
            if (supervisor->beforeDecision) supervisor->beforeDecision(*supervisor);
            supervisor->mutableTeam().tick();
        }
    }
};

// The scripted rig tracks nothing: three robots need only three marker entries.
RigBackendSettings threeRobots() {
    RigBackendSettings s;
    while (s.markers.robots.size() < 3)
        s.markers.robots.push_back(s.markers.robots.front());
    return s;
}

} // namespace

class RigSessionLifecycleTest : public QObject {
    Q_OBJECT
    QTemporaryDir tmp_;

private slots:
    void initTestCase() {
        QVERIFY(tmp_.isValid());
        coopdyna::testing::useTestSettings();
    }

    void aStopIsCheckpointedWhereTheRunStoppedAndResumesThere() {
        const QString dir = tmp_.filePath(QStringLiteral("stopped"));
        long cappedBefore = 0;
        int legsBefore = 0;
        long stoppedAt = 0;
        {
            auto owned = std::make_unique<ScriptedRig>();
            ScriptedRig* rig = owned.get();
            RigBackend engine(threeRobots(), std::move(owned));
            QSignalSpy legs(&engine, &RigBackend::legEnded);
            engine.prepare(RigSetup{TrialSetup{corridorMaze(), shortLegs(), dir}, {}, {}});
            engine.start();
            QCOMPARE(engine.state(), EngineState::Running);
            // Until a leg has been capped (that robot's run ends there; the others go on).
            const auto capped = [&legs] {
                long n = 0;
                for (const QList<QVariant>& l : legs)
                    n += l.at(0).value<LegRecord>().capped ? 1 : 0;
                return n;
            };
            while (capped() == 0 && !rig->supervisor->finished() && rig->supervisor->ticks() < 500)
                rig->decide(1);
            rig->decide(3);
            stoppedAt = rig->supervisor->ticks();
            qInfo("stopped at %ld, capped %ld, legs %lld", stoppedAt, capped(), legs.count());
            QVERIFY(!rig->supervisor->finished());
            cappedBefore = capped();
            QVERIFY2(cappedBefore > 0, "the test needs capped legs");
            legsBefore = int(legs.count());
            engine.stop();
            QCOMPARE(engine.state(), EngineState::Stopped);
            // The last look's checkpoint comes through the UI thread to the recorder.
            QTRY_VERIFY(
                QDir(dir).exists(QStringLiteral("events.log")) &&
                fileBytes(QDir(dir).filePath(QStringLiteral("events.log")))
                    .contains(QByteArray("stopped at decision ") + QByteArray::number(stoppedAt)));
            engine.flushRecording();
        }
        const ExperimentCheckpoint checkpoint =
            loadExperimentCheckpoint(sessionCheckpointPath(dir));
        GridExecutor restored(corridorMaze(), shortLegs(), 1);
        restoreCheckpoint(restored, checkpoint.executor, "checkpoint");
        QCOMPARE(restored.ticks(), stoppedAt); // where the run stopped, not an earlier point
        QCOMPARE(checkpoint.csvRows, long(legsBefore));
        QCOMPARE(checkpoint.cappedLegs, cappedBefore); // the true count, not 0

        // Resumed: the run goes on where it stopped; the checkpoint was read off the UI thread, and
        // the next checkpoint counts the earlier capped legs too.
        auto owned = std::make_unique<ScriptedRig>();
        ScriptedRig* rig = owned.get();
        RigBackend engine(threeRobots(), std::move(owned));
        QSignalSpy resumed(&engine, &RigBackend::sessionResumed);
        QSignalSpy errors(&engine, &RigBackend::errorOccurred);
        engine.resumeSession(dir);
        QVERIFY(resumed.isEmpty()); // not read on this thread
        QTRY_COMPARE(resumed.count(), 1);
        QVERIFY2(errors.isEmpty(),
                 errors.isEmpty() ? "" : qPrintable(errors.first().at(1).toString()));
        QCOMPARE(engine.resumeReadThread(), QStringLiteral("resume-reader"));
        QCOMPARE(resumed.first().at(2).value<long>(), stoppedAt);
        QCOMPARE(rig->startedAt, stoppedAt);
        QSignalSpy legs(&engine, &RigBackend::legEnded);
        rig->decide(20);
        const long stoppedAgain = rig->supervisor->ticks();
        long cappedAfter = 0;
        for (const QList<QVariant>& l : legs)
            cappedAfter += l.at(0).value<LegRecord>().capped ? 1 : 0;
        engine.stop();
        QTRY_VERIFY(
            fileBytes(QDir(dir).filePath(QStringLiteral("events.log")))
                .contains(QByteArray("stopped at decision ") + QByteArray::number(stoppedAgain)));
        engine.flushRecording();
        const ExperimentCheckpoint again = loadExperimentCheckpoint(sessionCheckpointPath(dir));
        QCOMPARE(again.cappedLegs, cappedBefore + cappedAfter);
        QCOMPARE(again.csvRows, long(legsBefore + legs.count()));
    }

    // Issue 29 on a rig session: the operator's edit takes effect right before the next decision
    // (every robot in its cell), is recorded with that decision, and a session killed with only
    // the start's checkpoint resumes with the change applied again at the same decision: the
    // legs are the uninterrupted session's, byte for byte, and the change is not recorded twice.
    void aMazeChangeTakesEffectBeforeADecisionAndIsReplayedOnResume() {
        const QString dir = tmp_.filePath(QStringLiteral("changed"));
        const QString killed = tmp_.filePath(QStringLiteral("changed-killed"));
        Maze opened = corridorMaze();
        opened.setObstacle({1, 1}, false);
        opened.setObstacle({2, 2}, false);
        constexpr int kTotal = 40;
        {
            auto owned = std::make_unique<ScriptedRig>();
            ScriptedRig* rig = owned.get();
            RigBackend engine(threeRobots(), std::move(owned));
            QSignalSpy applied(&engine, &RigBackend::mazeChangeApplied);
            engine.prepare(RigSetup{TrialSetup{corridorMaze(), shortLegs(), dir}, {}, {}});
            engine.start();
            rig->decide(3);
            engine.changeMaze({opened, MazeChangeTiming::NextDecision});
            QVERIFY(rig->supervisor->maze() == corridorMaze()); // not before the decision
            rig->decide(1);
            QVERIFY(rig->supervisor->maze() == opened);
            QVERIFY(rig->supervisor->team().maze() == opened);
            QTRY_COMPARE(applied.count(), 1);
            QCOMPARE(applied.at(0).at(0).toLongLong(), 3LL);
            engine.flushRecording();
            QVERIFY(fileBytes(QDir(dir).filePath(QStringLiteral("events.log")))
                        .contains("maze-changed decision=3 when=next-decision blocked=_ "
                                  "freed=1,1;2,2 goal=_"));
            // What a kill leaves now: the start's checkpoint and the change after it.
            QDir().mkpath(killed);
            for (const QString& f : QDir(dir).entryList(QDir::Files))
                QFile::copy(QDir(dir).filePath(f), QDir(killed).filePath(f));
            rig->decide(kTotal - 4);
            engine.flushRecording();
        }
        auto owned = std::make_unique<ScriptedRig>();
        ScriptedRig* rig = owned.get();
        RigBackend engine(threeRobots(), std::move(owned));
        QSignalSpy resumed(&engine, &RigBackend::sessionResumed);
        engine.resumeSession(killed);
        QTRY_COMPARE(resumed.count(), 1);
        QCOMPARE(rig->startedAt, 0L);
        QVERIFY(resumed.first().at(0).value<TrialSetup>().maze == corridorMaze());
        rig->decide(3);
        QVERIFY(rig->supervisor->maze() == corridorMaze());
        rig->decide(1);
        QVERIFY(rig->supervisor->maze() == opened); // replayed at decision 3
        rig->decide(kTotal - 4);
        engine.flushRecording();
        QCOMPARE(fileBytes(QDir(killed).filePath(QStringLiteral("legs.csv"))),
                 fileBytes(QDir(dir).filePath(QStringLiteral("legs.csv"))));
        QCOMPARE(
            fileBytes(QDir(killed).filePath(QStringLiteral("events.log"))).count("maze-changed"),
            1);
        engine.stop();
    }

    // The start of a run is checkpointed from a fresh team made on the recorder thread: the same
    // text as the supervisor's own team (which the UI thread no longer writes out).
    void theStartsCheckpointIsMadeOnTheRecorderThread() {
        const QString dir = tmp_.filePath(QStringLiteral("start"));
        auto owned = std::make_unique<ScriptedRig>();
        ScriptedRig* rig = owned.get();
        RigBackend engine(threeRobots(), std::move(owned));
        engine.prepare(RigSetup{TrialSetup{corridorMaze(), shortLegs(), dir}, {}, {}});
        engine.start();
        QCOMPARE(engine.state(), EngineState::Running);
        engine.flushRecording();
        QCOMPARE(engine.session().checkpointTextThreads(), QStringList{QStringLiteral("recorder")});
        QCOMPARE(engine.session().writerThreads(), QStringList{QStringLiteral("recorder")});
        const ExperimentCheckpoint checkpoint =
            loadExperimentCheckpoint(sessionCheckpointPath(dir));
        QCOMPARE(checkpoint.run, 1);
        QCOMPARE(checkpoint.csvRows, 0L);
        QVERIFY(checkpoint.executor == writeCheckpoint(rig->supervisor->team()));
        engine.stop();
    }

    // Legs that end after Stop was pressed but before the stop's last look (the rig's thread was
    // mid-cycle) are recorded, and the last look's checkpoint counts them.
    void legsEndingBetweenStopAndTheLastLookAreRecorded() {
        const QString dir = tmp_.filePath(QStringLiteral("late-legs"));
        auto owned = std::make_unique<ScriptedRig>();
        ScriptedRig* rig = owned.get();
        rig->lastLookLater = true;
        RigBackend engine(threeRobots(), std::move(owned));
        QSignalSpy legs(&engine, &RigBackend::legEnded);
        engine.prepare(RigSetup{TrialSetup{corridorMaze(), shortLegs(), dir}, {}, {}});
        engine.start();
        rig->decide(6);
        const qsizetype before = legs.count();
        engine.stop();
        QCOMPARE(engine.state(), EngineState::Stopped);
        // The rig's thread still decides before it sees the stop: legs end.
        while (legs.count() == before && !rig->supervisor->finished())
            rig->decide(1);
        QVERIFY(legs.count() > before);
        const long stoppedAt = rig->supervisor->ticks();
        const QString events = QDir(dir).filePath(QStringLiteral("events.log"));
        QTRY_VERIFY(fileBytes(events).contains(QByteArray("stopped at decision ") +
                                               QByteArray::number(stoppedAt)));
        engine.flushRecording();
        const QByteArray csv = fileBytes(QDir(dir).filePath(QStringLiteral("legs.csv")));
        QCOMPARE(long(csv.count('\n')) - 1, long(legs.count()));
        const ExperimentCheckpoint checkpoint =
            loadExperimentCheckpoint(sessionCheckpointPath(dir));
        QCOMPARE(checkpoint.csvRows, long(legs.count()));
    }

    // events.log on the rig names each cause by its key: the rig's pauses (each change of what
    // holds the robots, and what held them when they go on) and a Pause on a rig that cannot
    // freeze its robots, which stops the run (hardware-pause, at the decision it stopped at).
    void theEventLogNamesTheRigsPausesAndAPauseThatStops() {
        const QString dir = tmp_.filePath(QStringLiteral("events"));
        auto owned = std::make_unique<ScriptedRig>();
        ScriptedRig* rig = owned.get();
        RigBackend engine(threeRobots(), std::move(owned));
        engine.prepare(RigSetup{TrialSetup{corridorMaze(), shortLegs(), dir}, {}, {}});
        engine.start();
        QCOMPARE(engine.state(), EngineState::Running);
        rig->decide(3);
        emit rig->pauseChanged(rig::PauseCause::TrackingLost);
        emit rig->pauseChanged(rig::PauseCause::LinkLost);
        emit rig->pauseChanged(rig::PauseCause::None);
        emit rig->pauseChanged(rig::PauseCause::EmergencyStop); // recorded as the stop it is
        emit rig->pauseChanged(rig::PauseCause::None);          // nothing held them: no line
        QVERIFY(!rig->canPause());
        engine.pause();
        QCOMPARE(engine.state(), EngineState::Stopped);
        const QString log = QDir(dir).filePath(QStringLiteral("events.log"));
        // The stop's line comes from its last look, queued to the session.
        const auto stopped = [&log] {
            try {
                const std::vector<SessionEventLine> l = loadSessionEvents(log);
                return !l.empty() && l.back().event.type == SessionEventType::Stopped;
            } catch (const std::exception&) {
                return false; // not there yet
            }
        };
        QTRY_VERIFY(stopped());
        engine.flushRecording();
        using T = SessionEventType;
        std::vector<std::pair<T, std::optional<RunCause>>> seen;
        for (const SessionEventLine& l : loadSessionEvents(log))
            seen.emplace_back(l.event.type, l.event.cause);
        const std::vector<std::pair<T, std::optional<RunCause>>> expected = {
            {T::Started, std::nullopt},
            {T::Rig, std::nullopt},
            // No frame has come from this rig: its tracking lost is the camera's, as in the banner.
            {T::Paused, RunCause::CameraGone},
            {T::Paused, RunCause::LinkLost},
            {T::Resumed, RunCause::LinkLost},
            {T::Stopped, RunCause::HardwarePause}};
        QCOMPARE(seen.size(), expected.size());
        for (std::size_t i = 0; i < seen.size(); ++i)
            QVERIFY2(seen[i] == expected[i], qPrintable(QString::number(i)));
        const SessionEvent stop = loadSessionEvents(log).back().event;
        QCOMPARE(stop.field(QStringLiteral("decision")).toLong(), rig->supervisor->ticks());
        QCOMPARE(stop.text, QStringLiteral("stopped at decision %1").arg(rig->supervisor->ticks()));
    }
};

QTEST_MAIN(RigSessionLifecycleTest)
#include "RigSessionLifecycleTest.moc"
