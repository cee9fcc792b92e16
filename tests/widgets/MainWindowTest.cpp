// The main window as the operator uses it: E-STOP by button and by Esc, editing locked while a run
// goes, a refused setup reported once in the banner.
#include "MainWindow.h"

#include "ArenaView.h"
#include "NoticeBanner.h"
#include "StatusRateText.h"
#include "TrialControlsPanel.h"
#include "files/MazeFile.h"
#include "support/TestSettings.h"

#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>

using namespace coopdyna;

namespace {

Maze paperMaze() {
    const MazeLoad load = loadMazeFile(QStringLiteral(COOPDYNA_MAZE_DIR "/paper-two-robots.maze"));
    if (!load.maze) qFatal("%s", load.error.c_str());
    return *load.maze;
}

bool waitForState(QSignalSpy& spy, EngineState state) {
    auto last = [&] { return !spy.isEmpty() && spy.last().at(0).value<EngineState>() == state; };
    return last() || QTest::qWaitFor(last, 10000);
}

} // namespace

class MainWindowTest : public QObject {
    Q_OBJECT

    QTemporaryDir tmp_;

    GuiOptions options() const {
        GuiOptions o;
        o.recordDir = tmp_.filePath(QStringLiteral("session"));
        o.screenshot =
            tmp_.filePath(QStringLiteral("unused.png")); // no settings written, no dialogs
        o.grid = true; // these tests drive the grid executor; RigStationTest drives the rig
        return o;
    }

private slots:
    void initTestCase() {
        QVERIFY(tmp_.isValid());
        coopdyna::testing::useTestSettings();
    }

    void emergencyStopButtonAndEscReachTheStopPath() {
        MainWindow window(options(), paperMaze(), QString());
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QSignalSpy radio(&window.engine(), &TrialEngine::emergencyStopRequested);
        QSignalSpy states(&window.engine(), &TrialEngine::stateChanged);
        window.startOrResume();
        QVERIFY(waitForState(states, EngineState::Running));
        QTest::mouseClick(window.controls()->emergencyStopButton(), Qt::LeftButton);
        QCOMPARE(radio.count(), 1);
        QVERIFY(waitForState(states, EngineState::EmergencyStopped));

        window.startOrResume();
        QVERIFY(waitForState(states, EngineState::Running));
        window.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&window));
        QTest::keyClick(window.arenaView(), Qt::Key_Escape);
        QCOMPARE(radio.count(), 2);
        QVERIFY(waitForState(states, EngineState::EmergencyStopped));
    }

    void editingIsLockedWhileARunGoes() {
        MainWindow window(options(), paperMaze(), QString());
        window.show();
        QSignalSpy states(&window.engine(), &TrialEngine::stateChanged);
        window.startOrResume();
        QVERIFY(waitForState(states, EngineState::Running));
        QVERIFY(!window.arenaView()->editingEnabled());
        const Maze before = window.document().maze();
        window.document().beginStroke();
        window.document().paintCell({1, 0}, true);
        window.document().endStroke();
        window.document().resize(3, 3);
        QVERIFY(window.document().maze() == before);
        window.engine().stop();
        QVERIFY(waitForState(states, EngineState::Stopped));
        // An edit made before the next run cannot be undone while that run goes.
        window.document().setGoal({0, 7});
        QCOMPARE(window.document().undoStack()->count(), 1);
        window.startOrResume();
        QVERIFY(waitForState(states, EngineState::Running));
        window.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&window));
        QTest::keyClick(window.arenaView(), Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(window.document().maze().goal(), (Cell{0, 7}));
        window.engine().stop();
        QVERIFY(waitForState(states, EngineState::Stopped));
        QTest::keyClick(window.arenaView(), Qt::Key_Z, Qt::ControlModifier); // now it undoes
        QVERIFY(window.document().maze().goal() != (Cell{0, 7}));
        QVERIFY(waitForState(states, EngineState::Stopped));
        QVERIFY(window.arenaView()->editingEnabled());
        window.document().resize(3, 3);
        QCOMPARE(window.document().maze().rows(), 3);
    }

    void aSetupThatCannotRunIsReportedOnceAndChangesNothing() {
        Maze maze = paperMaze();
        const Cell g = maze.goal();
        for (Action a : kAllActions)
            if (maze.contains(neighbour(g, a))) maze.setObstacle(neighbour(g, a), true);
        MainWindow window(options(), maze, QString());
        window.show();
        QSignalSpy states(&window.engine(), &TrialEngine::stateChanged);
        window.startOrResume();
        window.startOrResume();
        QTest::qWait(100);
        QVERIFY(states.isEmpty());
        QCOMPARE(window.banner()->reportCount(), 1);
        QVERIFY(window.banner()->text().contains(QStringLiteral("cannot reach the goal")));
        QVERIFY(window.banner()->isVisible());
    }

    void trialSettingsAndWindowLayoutPersist() {
        GuiOptions o = options();
        o.screenshot.clear(); // a normal session: closing saves the settings
        {
            MainWindow window(o, paperMaze(), QString());
            window.show();
            ExperimentConfig c = window.controls()->config();
            c.seed = 4242;
            c.params.planningSteps = 37;
            window.controls()->setConfig(c);
            window.resize(1301,
                          1001); // above the docks' minimum size (the trial panel has a Rules row)
            QVERIFY(window.close());
        }
        MainWindow again(o, paperMaze(), QString());
        QCOMPARE(again.controls()->config().seed, std::uint64_t(4242));
        QCOMPARE(again.controls()->config().params.planningSteps, 37);
        QCOMPARE(again.size(), QSize(1301, 1001));
    }

    void statusRatesBelowOneASecondAreNotShownAsZero() {
        QCOMPARE(statusRateText(0.4), QStringLiteral("0.40 "));
        QCOMPARE(statusRateText(0.04), QStringLiteral("0.04 "));
        QCOMPARE(statusRateText(7.4), QStringLiteral("7.4 "));
        QCOMPARE(statusRateText(250.2), QStringLiteral("250 "));
        QCOMPARE(statusRateText(12345), QStringLiteral("12.3 k"));
        QCOMPARE(statusRateText(2.5e6), QStringLiteral("2.50 M"));
        QCOMPARE(statusRateText(0), QStringLiteral("0 "));
        QCOMPARE(statusRateText(-1), QStringLiteral("0 "));
        QCOMPARE(statusRateText(std::nan("")), QStringLiteral("0 "));
    }

    void cleanupTestCase() { QSettings().clear(); }
};

QTEST_MAIN(MainWindowTest)
#include "MainWindowTest.moc"
