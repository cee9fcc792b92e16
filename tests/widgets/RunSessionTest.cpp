// The run layer's session (app/run/RunSession.h): a fourth kind of run is one new RunBackend class
// (a scripted one here, standing in for a replay or agents over a broker), and the session routes
// to it as to the real grid executor: controls to the backend that runs, E-STOP to every one, the
// running backend's states and legs only, frames marked shown or not, a resume to the backend of
// the folder's kind, every backend's errors.
#include "RunSession.h"

#include "GridBackend.h"
#include "files/MazeFile.h"
#include "files/SessionResume.h"
#include "support/ShippedMaze.h"

#include <QDir>
#include <QFile>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>

using namespace coopdyna;

namespace {

// A backend the session has never heard of: it records what it is asked and reports what the
// test tells it to.
class ScriptedBackend : public RunBackend {
    Q_OBJECT
public:
    explicit ScriptedBackend(SessionKind kind) : kind_(kind) {}
    BackendTraits traits() const override {
        BackendTraits t;
        t.title = QStringLiteral("scripted agents");
        t.sessionKind = kind_;
        t.pointName = QStringLiteral("message");
        t.speed = BackendTraits::Speed::RealTime;
        t.camera = true;
        t.maxRobots = 3;
        return t;
    }
    EngineState state() const override { return state_; }
    bool emergencyStopLatched() const override { return latched_; }
    void prepare(const RigSetup& setup) override {
        calls << "prepare " + QString::number(setup.trial.config.seed);
    }
    void preview(const RigSetup&) override { calls << QStringLiteral("preview"); }
    void start() override {
        calls << QStringLiteral("start");
        set(EngineState::Running);
    }
    void pause() override { calls << QStringLiteral("pause"); }
    void stop() override { calls << QStringLiteral("stop"); }
    void emergencyStop() override {
        calls << QStringLiteral("estop");
        emit emergencyStopRequested();
        latched_ = state_ == EngineState::Running;
        set(EngineState::EmergencyStopped);
    }
    void releaseEmergencyStop() override { calls << QStringLiteral("release"); }
    void setSpeed(double) override { calls << QStringLiteral("speed"); }
    void resumeSession(const QString& directory) override {
        calls << "resume " + QDir(directory).dirName();
        emit sessionResumed(TrialSetup{}, 4, 17);
    }
    void changeMaze(const MazeChangeRequest&) override { emit mazeChangeApplied(9, "cells"); }
    void set(EngineState s) {
        state_ = s;
        emit stateChanged(s);
    }
    QStringList calls;

private:
    SessionKind kind_;
    EngineState state_ = EngineState::Idle;
    bool latched_ = false;
};

Maze paperMaze() {
    return testing::mazeOrFail(QStringLiteral(COOPDYNA_MAZE_DIR "/paper-two-robots.maze"));
}

// A session folder whose checkpoint says it was recorded by a run of `kind` (what
// RunSession::resumeSession goes by).
QString sessionFolderOfKind(const QTemporaryDir& dir, SessionKind kind, const QString& name) {
    const QString folder = dir.filePath(name);
    QDir().mkpath(folder);
    QFile f(sessionCheckpointPath(folder));
    if (!f.open(QIODevice::WriteOnly)) qFatal("cannot write the checkpoint");
    f.write("coopdyna-experiment-checkpoint 2\noptions ");
    f.write(QByteArray::fromStdString(sessionCheckpointOptions(ExperimentConfig{}, kind)));
    f.write("\n");
    return folder;
}

} // namespace

class RunSessionTest : public QObject {
    Q_OBJECT

private slots:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void aNewKindOfRunIsOneClassAndTheSessionRoutesToIt() {
        RunSession session;
        auto* scripted = new ScriptedBackend(SessionKind::Rig);
        const int grid = session.add(std::make_unique<GridBackend>());
        const int mine = session.add(std::unique_ptr<RunBackend>(scripted));
        QCOMPARE(session.backendCount(), 2);
        QCOMPARE(session.camera(), scripted); // the first backend with a camera
        QSignalSpy states(&session, &RunSession::stateChanged);
        QSignalSpy stops(&session, &RunSession::emergencyStopRequested);

        // Controls go to the backend that runs, and only there.
        QCOMPARE(session.currentIndex(), grid);
        session.select(mine);
        QCOMPARE(states.count(), 1); // select says the state of the backend now running
        QCOMPARE(states.last().at(0).value<EngineState>(), EngineState::Idle);
        QCOMPARE(session.traits().title, QStringLiteral("scripted agents"));
        session.prepare(RigSetup{TrialSetup{paperMaze(), ExperimentConfig{}, {}}, {}, {}});
        session.start();
        session.pause();
        session.setSpeed(2);
        QCOMPARE(scripted->calls,
                 QStringList({"prepare " + QString::number(ExperimentConfig{}.seed), "start",
                              "pause", "speed"}));
        QCOMPARE(states.last().at(0).value<EngineState>(), EngineState::Running);
        QVERIFY(session.anyRunGoing());

        // E-STOP reaches every backend, whichever runs; the latch is the running one's.
        session.select(grid);
        scripted->calls.clear();
        session.emergencyStop();
        QCOMPARE(scripted->calls, QStringList({"estop"}));
        QCOMPARE(stops.count(), 2); // the grid's and the scripted backend's radio paths
        QVERIFY(!session.emergencyStopLatched()); // the grid had no run to hold
        session.select(mine);
        QVERIFY(session.emergencyStopLatched());

        // Only the running backend's states reach the window; a frame says whether it is shown.
        states.clear();
        session.select(grid);
        states.clear();
        scripted->set(EngineState::Paused);
        QCOMPARE(states.count(), 0);
        QSignalSpy frames(&session, &RunSession::frameReady);
        emit scripted->frameReady(QImage(4, 4, QImage::Format_RGB32));
        QCOMPARE(frames.count(), 1);
        QCOMPARE(frames.last().at(1).toBool(), false);
        session.select(mine);
        emit scripted->frameReady(QImage(4, 4, QImage::Format_RGB32));
        QCOMPARE(frames.last().at(1).toBool(), true);

        // Every backend's errors reach the window; a change says the unit it was counted in.
        QSignalSpy errors(&session, &RunSession::errorOccurred);
        emit session.backend(grid).errorOccurred(RunCause::Recording, QStringLiteral("disk full"));
        QCOMPARE(errors.count(), 1);
        QSignalSpy changes(&session, &RunSession::mazeChangeApplied);
        session.changeMaze(MazeChangeRequest{paperMaze(), MazeChangeTiming::NextDecision});
        QCOMPARE(changes.count(), 1);
        QCOMPARE(changes.last().at(2).toString(), QStringLiteral("message"));
    }

    void aResumeGoesToTheBackendOfTheFoldersKindWhichThenRuns() {
        RunSession session;
        auto* scripted = new ScriptedBackend(SessionKind::Rig);
        const int grid = session.add(std::make_unique<GridBackend>());
        const int mine = session.add(std::unique_ptr<RunBackend>(scripted));
        QTemporaryDir dir;
        QSignalSpy resumed(&session, &RunSession::sessionResumed);
        session.resumeSession(
            sessionFolderOfKind(dir, SessionKind::Rig, QStringLiteral("rig-run")));
        QCOMPARE(scripted->calls, QStringList({"resume rig-run"}));
        QCOMPARE(resumed.count(), 1);
        QCOMPARE(resumed.last().at(3).toInt(), mine);
        QCOMPARE(session.currentIndex(), mine); // the resumed run is the one shown

        // A grid folder goes to the grid executor, whichever runs: it reads it on its thread and
        // names what is wrong (this one holds no real checkpoint).
        QSignalSpy errors(&session, &RunSession::errorOccurred);
        session.resumeSession(
            sessionFolderOfKind(dir, SessionKind::Grid, QStringLiteral("grid-run")));
        QVERIFY(errors.wait(5000));
        QCOMPARE(errors.last().at(0).value<RunCause>(), RunCause::Resume);
        QCOMPARE(scripted->calls.size(), 1);
        QCOMPARE(session.currentIndex(), mine); // nothing resumed: nothing changed
        Q_UNUSED(grid);
    }

    void theGridExecutorRunsToItsEndThroughTheSession() {
        RunSession session;
        session.add(std::make_unique<GridBackend>());
        QSignalSpy states(&session, &RunSession::stateChanged);
        QSignalSpy legs(&session, &RunSession::legEnded);
        TrialSetup setup{paperMaze(), ExperimentConfig{}, {}};
        setup.config.mode = ExperimentMode::Cooperative;
        setup.config.robots = 2;
        setup.config.trials = 2;
        setup.config.params.planningSteps = 10;
        session.setSpeed(0);
        session.prepare(RigSetup{setup, {}, {}});
        session.start();
        QVERIFY(QTest::qWaitFor(
            [&] {
                return !states.isEmpty() &&
                       states.last().at(0).value<EngineState>() == EngineState::Finished;
            },
            20000));
        // Two robots, two trials, a leg out and one home each: every leg the run records.
        QCOMPARE(legs.count(), 2 * 2 * 2);
        QVERIFY(!session.anyRunGoing());
    }
};

QTEST_MAIN(RunSessionTest)
#include "RunSessionTest.moc"
