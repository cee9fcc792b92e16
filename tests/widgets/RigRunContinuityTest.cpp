// A run on the simulated rig goes on across what the operator does to it: the maze changed while
// the team drives (issue 29), and a Stop mid-drive resumed at the decision it stopped at (issue
// 27).
#include "ArenaView.h"
#include "MainWindow.h"
#include "WindowBackends.h"
#include "files/MazeFile.h"
#include "files/SessionEventLog.h"
#include "support/FileBytes.h"
#include "support/TestSettings.h"

#include <QAction>
#include <QDir>
#include <QSignalSpy>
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

bool waitForState(RigBackend& rig, EngineState state, int timeoutMs = 10000) {
    return rig.state() == state || QTest::qWaitFor([&] { return rig.state() == state; }, timeoutMs);
}

} // namespace

class RigRunContinuityTest : public QObject {
    Q_OBJECT

    QTemporaryDir tmp_;
    int session_ = 0;

    GuiOptions options() {
        GuiOptions o;
        o.recordDir = tmp_.filePath(QStringLiteral("session-%1").arg(++session_));
        o.screenshot =
            tmp_.filePath(QStringLiteral("unused.png")); // no settings written, no dialogs
        o.timeScale = 4.0;
        return o;
    }

private slots:
    void initTestCase() {
        QVERIFY(tmp_.isValid());
        coopdyna::testing::useTestSettings();
    }

    // Issue 29 on the simulated rig: an obstacle painted while the team drives takes effect at a
    // decision (RigBackend's hook on the rig's thread), and the arena's team has it.
    void theMazeChangesOnTheSimulatedRigWhileTheTeamDrives() {
        MainWindow window(options(), paperMaze(), QString());
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        window.findChild<QAction*>(QStringLiteral("tool-obstacles"))->trigger();
        QSignalSpy applied(&rigOf(window), &RigBackend::mazeChangeApplied);
        window.startOrResume();
        QVERIFY(waitForState(rigOf(window), EngineState::Running));
        const auto team = [&] { return window.arenaView()->team(); };
        QTRY_VERIFY_WITH_TIMEOUT(team() && team()->state == EngineState::Running, 10000);
        const auto claimed = [&](Cell c) {
            for (const RobotSnapshot& r : team()->robots)
                if (r.position == c || r.drivingTo == c) return true;
            return false;
        };
        const Cell corner = claimed(Cell{0, 7}) ? Cell{5, 0} : Cell{0, 7};
        const double side = window.arenaView()->maze().cellSide();
        const QPoint at = window.arenaView()
                              ->groundToWidget()
                              .map(QPointF((corner.col + 0.5) * side, (corner.row + 0.5) * side))
                              .toPoint();
        QTest::mouseClick(window.arenaView(), Qt::LeftButton, {}, at);
        QVERIFY(window.document().maze().isObstacle(corner));
        QVERIFY(applied.wait(10000));
        QTRY_VERIFY_WITH_TIMEOUT(team()->maze.isObstacle(corner), 5000);
        QVERIFY(team()->maze == window.document().maze());
        rigOf(window).flushRecording();
        const QByteArray events =
            fileBytes(QDir(window.sessionDirectory()).filePath(QStringLiteral("events.log")));
        QVERIFY2(events.contains(QByteArray("blocked=") + QByteArray::number(corner.row) + ',' +
                                 QByteArray::number(corner.col)),
                 events.constData());
        window.stop();
    }

    // Issue 27, nothing lost: a simulated-rig run stopped at decision D (long before its first
    // leg ends, mid-drive as a Stop usually is) resumes right before decision D: the checkpoint
    // of the decision being driven, not the run's start.
    void aRigRunStoppedMidDriveResumesAtTheDecisionItStoppedAt() {
        QString dir;
        long stoppedAt = 0;
        {
            MainWindow window(options(), paperMaze(), QString());
            window.show();
            QVERIFY(QTest::qWaitForWindowExposed(&window));
            window.startOrResume();
            QVERIFY(waitForState(rigOf(window), EngineState::Running));
            QTRY_VERIFY_WITH_TIMEOUT(
                window.arenaView()->team() && window.arenaView()->team()->tick >= 4, 20000);
            dir = window.sessionDirectory();
            window.stop();
            QVERIFY(waitForState(rigOf(window), EngineState::Stopped));
            QTRY_VERIFY_WITH_TIMEOUT(fileBytes(QDir(dir).filePath(QStringLiteral("events.log")))
                                         .contains("stopped cause=operator-stop decision="),
                                     5000);
            rigOf(window).flushRecording();
            for (const SessionEventLine& l :
                 loadSessionEvents(QDir(dir).filePath(QStringLiteral("events.log"))))
                if (l.event.type == SessionEventType::Stopped)
                    stoppedAt = l.event.field(QStringLiteral("decision")).toLong();
            QVERIFY(stoppedAt >= 4);
        }
        MainWindow window(options(), paperMaze(), QString());
        window.show();
        QSignalSpy resumed(&rigOf(window), &RigBackend::sessionResumed);
        window.resumeSession(dir);
        QTRY_COMPARE_WITH_TIMEOUT(resumed.count(), 1, 10000);
        const long at = resumed.first().at(2).value<long>();
        QVERIFY2(at == stoppedAt || at == stoppedAt - 1,
                 qPrintable(QStringLiteral("stopped at %1, resumed at %2").arg(stoppedAt).arg(at)));
        QVERIFY(waitForState(rigOf(window), EngineState::Running));
        QTRY_VERIFY_WITH_TIMEOUT(
            window.arenaView()->team() && window.arenaView()->team()->tick > stoppedAt, 20000);
        window.stop();
    }
};

QTEST_MAIN(RigRunContinuityTest)
#include "RigRunContinuityTest.moc"
