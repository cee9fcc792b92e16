// The main window as the operator uses it: E-STOP by button and by Esc, editing locked while a run
// goes, a refused setup reported once in the banner, the floor's defects of issue 27.
// Over 600 lines because QtTest runs one test object per binary and these cases share its window
// set-up; a second binary would build and start the window again for each.
#include "MainWindow.h"

#include "ArenaView.h"
#include "EmergencyStopKey.h"
#include "GridBackend.h"
#include "NoticeBanner.h"
#include "StatusFields.h"
#include "StatusRateText.h"
#include "TrialControlsPanel.h"
#include "WindowBackends.h"
#include "WorldModelsPanel.h"
#include "files/MazeFile.h"
#include "support/TestSettings.h"

#include <QAction>
#include <QApplication>
#include <QClipboard>
#include <QComboBox>
#include <QDialog>
#include <QDir>
#include <QFile>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <algorithm>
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

    // Where a click lands in cell `c` of the window's arena.
    static QPoint cellCentre(MainWindow& window, Cell c) {
        const double side = window.arenaView()->maze().cellSide();
        return window.arenaView()
            ->groundToWidget()
            .map(QPointF((c.col + 0.5) * side, (c.row + 0.5) * side))
            .toPoint();
    }
    // A dead-end corner of the paper maze no robot of `team` stands on: blocking it closes no
    // robot's way.
    static Cell freeDeadEndCorner(const TeamSnapshot& team) {
        for (const RobotSnapshot& r : team.robots)
            if (r.position == Cell{0, 7}) return Cell{5, 0};
        return Cell{0, 7};
    }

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
        QSignalSpy radio(&gridOf(window), &GridBackend::emergencyStopRequested);
        QSignalSpy states(&gridOf(window), &GridBackend::stateChanged);
        window.startOrResume();
        QVERIFY(waitForState(states, EngineState::Running));
        QSignalSpy runs(&gridOf(window), &GridBackend::runStarted);
        QTRY_VERIFY(window.arenaView()->team() && window.arenaView()->team()->tick > 0);
        QTest::mouseClick(window.controls()->emergencyStopButton(), Qt::LeftButton);
        QCOMPARE(radio.count(), 1);
        QVERIFY(waitForState(states, EngineState::EmergencyStopped));

        // Issue 27: the E-STOP latches. The run is held where it stood; Start is refused, saying
        // how to go on; only the release (asked first) continues the same run.
        QVERIFY(window.emergencyStopLatched());
        QVERIFY(window.controls()->releaseButton()->isVisible());
        QVERIFY(!window.banner()->isActive(WindowCause::RunSummary)); // held, not ended
        QTRY_VERIFY(window.arenaView()->team()->state == EngineState::EmergencyStopped);
        const long heldAt = window.arenaView()->team()->tick;
        window.startOrResume();
        QVERIFY2(window.banner()->text().contains(QStringLiteral("The E-STOP holds run 1")),
                 qPrintable(window.banner()->text()));
        QTest::qWait(100); // nothing is sent: the run stays held
        QCOMPARE(gridOf(window).state(), EngineState::EmergencyStopped);
        QCOMPARE(window.arenaView()->team()->tick, heldAt);
        QStringList asked;
        bool answer = false;
        window.setConfirm([&](const QString& title, const QString& text) {
            asked << title + QStringLiteral(" | ") + text;
            return answer;
        });
        QTest::mouseClick(window.controls()->releaseButton(), Qt::LeftButton);
        QCOMPARE(asked.size(), 1); // asked; "no" keeps it held
        QVERIFY(asked.first().contains(QStringLiteral("run 1 goes on")));
        QTest::qWait(50);
        QCOMPARE(gridOf(window).state(), EngineState::EmergencyStopped);
        answer = true;
        QTest::mouseClick(window.controls()->releaseButton(), Qt::LeftButton);
        QVERIFY(waitForState(states, EngineState::Running));
        QVERIFY(!window.emergencyStopLatched());
        QVERIFY(!window.controls()->releaseButton()->isVisible());
        QTRY_VERIFY(window.arenaView()->team()->tick > heldAt); // the same run goes on from there
        QCOMPARE(runs.count(), 0);                              // no new run was started
        QCOMPARE(window.arenaView()->team()->run, 1);
        window.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&window));
        QTest::keyClick(window.arenaView(), Qt::Key_Escape);
        QCOMPARE(radio.count(), 2);
        QVERIFY(waitForState(states, EngineState::EmergencyStopped));
    }

    // Issue 27: a maze edit while the E-STOP holds a run is a change of the held run's world
    // (applied once it goes on), not a new maze: the run's picture stays, no "no longer matches
    // run 1" notice, no "a trial runs" refusal, and the change applies after the release.
    void aMazeEditWhileTheEstopHoldsARunKeepsItsPictureAndAppliesOnRelease() {
        MainWindow window(options(), paperMaze(), QString());
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        window.findChild<QAction*>(QStringLiteral("tool-obstacles"))->trigger();
        QSignalSpy states(&gridOf(window), &GridBackend::stateChanged);
        QSignalSpy applied(&gridOf(window), &GridBackend::mazeChangeApplied);
        window.startOrResume();
        QVERIFY(waitForState(states, EngineState::Running));
        const auto team = [&] { return window.arenaView()->team(); };
        QTRY_VERIFY(team() && team()->tick > 0);
        QTest::mouseClick(window.controls()->emergencyStopButton(), Qt::LeftButton);
        QVERIFY(waitForState(states, EngineState::EmergencyStopped));
        QVERIFY(window.emergencyStopLatched());
        QTRY_VERIFY(team()->state == EngineState::EmergencyStopped);
        const Cell corner = freeDeadEndCorner(*team());
        QTest::mouseClick(window.arenaView(), Qt::LeftButton, {}, cellCentre(window, corner));
        QVERIFY(window.document().maze().isObstacle(corner));
        QVERIFY(team()); // the held run's picture stays
        QVERIFY(!window.banner()->isActive(WindowCause::LearnedKept));
        QVERIFY2(!window.banner()->text().contains(QStringLiteral("a trial runs")),
                 qPrintable(window.banner()->text()));
        QTest::qWait(200); // at the default 20 ticks/s a run going on would apply it meanwhile
        QVERIFY(applied.isEmpty()); // held: the run has not gone on
        window.setConfirm([](const QString&, const QString&) { return true; });
        QTest::mouseClick(window.controls()->releaseButton(), Qt::LeftButton);
        QVERIFY(waitForState(states, EngineState::Running));
        QTRY_VERIFY(!applied.isEmpty());
        QTRY_VERIFY(team()->maze.isObstacle(corner));
        QCOMPARE(team()->run, 1);
    }

    // While a run goes only obstacles and the goal may change (issue 29): the size, the homes and
    // the undo of an edit of the size are refused with the reason, and allowed once it stops.
    void onlyObstaclesAndTheGoalChangeWhileARunGoes() {
        MainWindow window(options(), paperMaze(), QString());
        window.show();
        QSignalSpy states(&gridOf(window), &GridBackend::stateChanged);
        window.document().resize(7, 8); // before the run
        window.startOrResume();
        QVERIFY(waitForState(states, EngineState::Running));
        QVERIFY(window.arenaView()->editingEnabled());
        const Maze before = window.document().maze();
        window.document().resize(3, 3);
        QVERIFY(window.document().maze() == before);
        QVERIFY2(window.banner()->text().contains(
                     QStringLiteral("Only obstacles and the goal can change while a run is going")),
                 qPrintable(window.banner()->text()));
        window.document().setHome(1, {6, 0});
        QVERIFY(window.document().maze() == before);
        window.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&window));
        QTest::keyClick(window.arenaView(), Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(window.document().maze().rows(), 7); // the resize is not undone
        gridOf(window).stop();
        QVERIFY(waitForState(states, EngineState::Stopped));
        QTest::keyClick(window.arenaView(), Qt::Key_Z, Qt::ControlModifier); // now it undoes
        QCOMPARE(window.document().maze().rows(), 6);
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
        QSignalSpy states(&gridOf(window), &GridBackend::stateChanged);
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
            window.controls()->rigTimeScaleBox()->setValue(5.0); // a session resumed later keeps it
            window.resize(1301,
                          1001); // above the docks' minimum size (the trial panel has a Rules row)
            QVERIFY(window.close());
        }
        MainWindow again(o, paperMaze(), QString());
        QCOMPARE(again.controls()->config().seed, std::uint64_t(4242));
        QCOMPARE(again.controls()->config().params.planningSteps, 37);
        QCOMPARE(again.size(), QSize(1301, 1001));
        QCOMPARE(again.controls()->rigTimeScale(), 5.0);
        QCOMPARE(rigOf(again).timeScale(), 5.0); // and the simulated rig runs at it
    }

    void statusRatesBelowOneASecondAreNotShownAsZero() {
        QCOMPARE(statusRateText(0.4), QStringLiteral("0.40 "));
        QCOMPARE(statusRateText(0.04), QStringLiteral("0.04 "));
        QCOMPARE(statusRateText(7.4), QStringLiteral("7.4 "));
        QCOMPARE(statusRateText(250.2), QStringLiteral("250 "));
        QCOMPARE(statusRateText(12345), QStringLiteral("12.3k "));
        QCOMPARE(statusRateText(2.5e6), QStringLiteral("2.50M "));
        QCOMPARE(statusRateText(0), QStringLiteral("0 "));
        QCOMPARE(statusRateText(-1), QStringLiteral("0 "));
        QCOMPARE(statusRateText(std::nan("")), QStringLiteral("0 "));
        // In the status bar: the prefix stays with the number, the unit is a word of its own.
        QStatusBar bar;
        StatusFields fields(&bar);
        fields.setRunner(false, QStringLiteral("grid"));
        TeamSnapshot s;
        s.state = EngineState::Running;
        s.ticksPerSecond = 1234;
        s.planningStepsPerSecond = 1.2e6;
        fields.showSnapshot(s);
        QCOMPARE(fields.rateText(), QStringLiteral("1.2k ticks/s"));
        QCOMPARE(fields.planningText(), QStringLiteral("1.20M planning steps/s"));
    }

    // The state label says what the run does and why; grid mode never claims a rig; a refused
    // action says why in the banner, and the refusal goes once the state changes.
    void theStateLabelSaysWhyAndRefusalsSayWhyUntilTheStateChanges() {
        MainWindow window(options(), paperMaze(), QString());
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        StatusFields* status = window.statusFields();
        QCOMPARE(status->stateText(), QStringLiteral("ready"));
        QCOMPARE(status->runnerText(), QStringLiteral("grid executor"));
        QVERIFY(!status->runnerText().contains(QStringLiteral("rig")));
        QCOMPARE(status->cameraText(), QStringLiteral("camera: n/a"));
        // The home tool, chosen before the run (homes are locked while it goes).
        window.findChild<QAction*>(QStringLiteral("tool-home"))->trigger();
        QCOMPARE(window.arenaView()->tool(), MazeTool::Home);
        window.stop(); // nothing to stop
        QVERIFY(window.banner()->text().contains(QStringLiteral("Nothing to stop")));
        QSignalSpy states(&gridOf(window), &GridBackend::stateChanged);
        window.startOrResume();
        QVERIFY(waitForState(states, EngineState::Running));
        QCOMPARE(status->stateText(), QStringLiteral("running"));
        QVERIFY(!window.banner()->isActive(WindowCause::RefusedStop)); // stale: cleared
        window.pause();
        QVERIFY(waitForState(states, EngineState::Paused));
        QCOMPARE(status->stateText(), QStringLiteral("paused by the operator"));
        // A click with the home tool while the run goes: refused, with the reason.
        const Maze before = window.document().maze();
        QTest::mouseClick(window.arenaView(), Qt::LeftButton, {},
                          window.arenaView()->rect().center());
        QVERIFY(window.document().maze() == before);
        QVERIFY(window.banner()->isVisible());
        QVERIFY2(window.banner()->text().contains(
                     QStringLiteral("Only obstacles and the goal can change while a run is going")),
                 qPrintable(window.banner()->text()));
        window.stop();
        QVERIFY(waitForState(states, EngineState::Stopped));
        QCOMPARE(status->stateText(), QStringLiteral("stopped by the operator"));
        QVERIFY(!window.banner()->isActive(WindowCause::RefusedEdit));
        QVERIFY(!window.banner()->isVisible() ||
                !window.banner()->text().contains(QStringLiteral("Only obstacles")));
        window.startOrResume();
        QVERIFY(waitForState(states, EngineState::Running));
        window.emergencyStop();
        QVERIFY(waitForState(states, EngineState::EmergencyStopped));
        QVERIFY2(status->stateText().startsWith(QStringLiteral("E-STOP")),
                 qPrintable(status->stateText()));
    }

    // Issue 29: during a run the operator paints an obstacle; the run takes it at the next tick
    // (the arena's team has it, events.log has it); an obstacle on a robot is refused naming the
    // robot and the document stays; Undo takes the edit back in the run too.
    void theMazeChangesDuringARunAndUndoChangesItBack() {
        MainWindow window(options(), paperMaze(), QString());
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        window.findChild<QAction*>(QStringLiteral("tool-obstacles"))->trigger();
        QSignalSpy states(&gridOf(window), &GridBackend::stateChanged);
        QSignalSpy applied(&gridOf(window), &GridBackend::mazeChangeApplied);
        window.startOrResume();
        QVERIFY(waitForState(states, EngineState::Running));
        window.pause();
        QVERIFY(waitForState(states, EngineState::Paused));
        const auto team = [&] { return window.arenaView()->team(); };
        QVERIFY(
            QTest::qWaitFor([&] { return team() && team()->state == EngineState::Paused; }, 5000));
        QVERIFY(window.findChild<QAction*>(QStringLiteral("tool-obstacles"))->isEnabled());
        QVERIFY(!window.findChild<QAction*>(QStringLiteral("tool-home"))->isEnabled());
        const Cell corner = freeDeadEndCorner(*team());
        const auto centreOf = [&](Cell c) { return cellCentre(window, c); };
        QTest::mouseClick(window.arenaView(), Qt::LeftButton, {}, centreOf(corner));
        QVERIFY(window.document().maze().isObstacle(corner));
        QVERIFY(!team()->maze.isObstacle(corner)); // not yet: at the next tick
        const long tick = team()->tick;
        gridOf(window).step();
        QVERIFY(applied.wait(5000));
        QCOMPARE(applied.at(0).at(0).toLongLong(), tick);
        QVERIFY(QTest::qWaitFor([&] { return team()->maze.isObstacle(corner); }, 5000));
        QVERIFY(team()->maze == window.document().maze());

        // On a robot away from the homes and the goal (which are never painted): refused, naming
        // it; the document is as it was.
        const auto awayRobot = [&]() -> std::optional<RobotSnapshot> {
            const Maze& m = window.document().maze();
            for (const RobotSnapshot& r : team()->robots) {
                bool marked = r.position == m.goal();
                for (int h = 1; h <= kMaxMarkedHome; ++h)
                    marked = marked || m.markedHome(h) == r.position;
                if (!marked) return r;
            }
            return std::nullopt;
        };
        while (!awayRobot()) {
            const long at = team()->tick;
            gridOf(window).step();
            QVERIFY(QTest::qWaitFor([&] { return team()->tick > at; }, 5000));
        }
        const Maze before = window.document().maze();
        const RobotSnapshot robot = *awayRobot();
        QTest::mouseClick(window.arenaView(), Qt::LeftButton, {}, centreOf(robot.position));
        QVERIFY(window.document().maze() == before);
        QVERIFY2(
            window.banner()->text().contains(QStringLiteral("robot %1 stands on it").arg(robot.id)),
            qPrintable(window.banner()->text()));

        // Undo during the run: the corner is free again, in the document and then in the run.
        window.findChild<QAction*>(QStringLiteral("edit-undo"))->trigger();
        QVERIFY(!window.document().maze().isObstacle(corner));
        gridOf(window).step();
        QVERIFY(applied.wait(5000));
        QVERIFY(QTest::qWaitFor([&] { return !team()->maze.isObstacle(corner); }, 5000));
        window.stop();
        QVERIFY(waitForState(states, EngineState::Stopped));
    }

    // File ▸ Open of a bad maze names it; a second bad one replaces that line (not stacked, not
    // kept); a good one clears it.
    void aSecondBadMazeReplacesTheFirstError() {
        MainWindow window(options(), paperMaze(), QString());
        window.show();
        const auto write = [&](const QString& name, const QByteArray& text) {
            QFile f(tmp_.filePath(name));
            if (!f.open(QIODevice::WriteOnly)) qFatal("cannot write");
            f.write(text);
            return f.fileName();
        };
        const QString first = write(QStringLiteral("first.maze"), "; cell: 0.25\nS..X\n");
        const QString second = write(QStringLiteral("second.maze"), "; cell: zero\nS..G\n");
        const Maze before = window.document().maze();
        QVERIFY(!window.openMazeFile(first));
        QVERIFY(window.banner()->text().contains(QStringLiteral("first.maze")));
        QVERIFY(!window.openMazeFile(second));
        QVERIFY2(window.banner()->text().contains(QStringLiteral("second.maze")) &&
                     !window.banner()->text().contains(QStringLiteral("first.maze")),
                 qPrintable(window.banner()->text()));
        QVERIFY(window.document().maze() == before);
        QVERIFY(window.openMazeFile(QStringLiteral(COOPDYNA_MAZE_DIR "/figure1-4x4.maze")));
        QVERIFY(!window.banner()->isActive(WindowCause::MazeFile));
        QVERIFY(!window.banner()->isVisible());
    }

    void redoIsOnCtrlYToo() {
        MainWindow window(options(), paperMaze(), QString());
        window.show();
        window.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&window));
        const Cell goal = window.document().maze().goal();
        window.document().setGoal({0, 7});
        QTest::keyClick(window.arenaView(), Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(window.document().maze().goal(), goal);
        QTest::keyClick(window.arenaView(), Qt::Key_Y, Qt::ControlModifier);
        QCOMPARE(window.document().maze().goal(), (Cell{0, 7}));
        QTest::keyClick(window.arenaView(), Qt::Key_Z, Qt::ControlModifier);
        QTest::keyClick(window.arenaView(), Qt::Key_Z,
                        Qt::ControlModifier | Qt::ShiftModifier); // the platform's own
        QCOMPARE(window.document().maze().goal(), (Cell{0, 7}));
    }

    // Esc while a menu is open only closes the menu (issue 27: a run was lost to one key); F12,
    // the dedicated key, is E-STOP with the menu open, in a dialog and in an editor; Esc with
    // nothing that takes it is E-STOP.
    void escapeClosesAMenuOnlyAndTheDedicatedKeyAlwaysStops() {
        MainWindow window(options(), paperMaze(), QString());
        window.show();
        window.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&window));
        QSignalSpy states(&gridOf(window), &GridBackend::stateChanged);
        QSignalSpy radio(&gridOf(window), &GridBackend::emergencyStopRequested);
        // A settings editor with the keyboard when the run starts: the keyboard goes to the arena,
        // so that Esc is E-STOP in the run.
        QSpinBox* rows = nullptr;
        for (QSpinBox* box : window.findChildren<QSpinBox*>())
            if (box->prefix() == QStringLiteral("rows ")) rows = box;
        QVERIFY(rows);
        rows->setFocus();
        QTRY_VERIFY(EmergencyStopKey::editorHasFocus());
        window.startOrResume();
        QVERIFY(waitForState(states, EngineState::Running));
        QTRY_VERIFY(!EmergencyStopKey::editorHasFocus());
        QMenu* run = nullptr;
        for (QAction* a : window.menuBar()->actions())
            if (a->text().remove('&') == QStringLiteral("Run")) run = a->menu();
        QVERIFY(run);

        // A menu open + Esc: the menu closes, the run goes on.
        run->popup(window.mapToGlobal(QPoint(40, 40)));
        QTRY_VERIFY(run->isVisible());
        QCOMPARE(EmergencyStopKey::escapeIsTakenBy(), QStringLiteral("an open menu or popup"));
        QTest::keyClick(run, Qt::Key_Escape);
        QTRY_VERIFY(!run->isVisible());
        QCOMPARE(window.emergencyStopKey()->count(), 0);
        QCOMPARE(radio.count(), 0);
        QCOMPARE(gridOf(window).state(), EngineState::Running);

        // A menu open + F12: E-STOP, once.
        run->popup(window.mapToGlobal(QPoint(40, 40)));
        QTRY_VERIFY(run->isVisible());
        QTest::keyClick(run, Qt::Key_F12);
        QCOMPARE(radio.count(), 1);
        QCOMPARE(window.emergencyStopKey()->count(), 1);
        QVERIFY(waitForState(states, EngineState::EmergencyStopped));
        run->close();
        QTRY_VERIFY(!run->isVisible());

        // No popup, no editor: Esc is E-STOP.
        window.releaseEmergencyStop(); // the held run goes on
        QVERIFY(waitForState(states, EngineState::Running));
        window.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&window));
        window.arenaView()->setFocus();
        QTRY_COMPARE(QApplication::focusWidget(), window.arenaView());
        QCOMPARE(EmergencyStopKey::escapeIsTakenBy(), QString());
        QTest::keyClick(window.arenaView(), Qt::Key_Escape);
        QCOMPARE(radio.count(), 2);
        QVERIFY(waitForState(states, EngineState::EmergencyStopped));

        // An editor with the keyboard: Esc is the editor's; F12 still stops.
        window.releaseEmergencyStop(); // the held run goes on
        QVERIFY(waitForState(states, EngineState::Running));
        auto* editor = new QLineEdit(&window);
        editor->show();
        editor->setFocus();
        QTRY_COMPARE(QApplication::focusWidget(), editor);
        QTest::keyClick(editor, Qt::Key_Escape);
        QCOMPARE(radio.count(), 2);
        QCOMPARE(gridOf(window).state(), EngineState::Running);
        QTest::keyClick(editor, Qt::Key_F12);
        QCOMPARE(radio.count(), 3);
        QVERIFY(waitForState(states, EngineState::EmergencyStopped));
        delete editor;

        // A dialog (non-modal, its own window) with the keyboard: Esc cancels it only.
        window.releaseEmergencyStop();
        QVERIFY(waitForState(states, EngineState::Running));
        QDialog dialog(&window);
        dialog.show();
        dialog.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&dialog));
        QCOMPARE(EmergencyStopKey::escapeIsTakenBy(&dialog), QStringLiteral("a dialog"));
        QTest::keyClick(&dialog, Qt::Key_Escape);
        QTRY_VERIFY(!dialog.isVisible());
        QCOMPARE(radio.count(), 3);
        QCOMPARE(gridOf(window).state(), EngineState::Running);
        QCOMPARE(window.emergencyStopKey()->count(), 3);
        // The controls say which keys are E-STOP.
        QVERIFY(
            window.controls()->emergencyStopButton()->toolTip().contains(QStringLiteral("F12")));
        window.stop();
        QVERIFY(waitForState(states, EngineState::Stopped));
    }

    // "Look" is the default tool: a stray click on the arena edits nothing (issue 27: the default
    // painted an obstacle and wiped the last run's arrows). A deliberate edit after a run keeps the
    // learned state and says so; Undo back to the run's maze shows it again.
    void lookIsTheDefaultToolAndAnEditKeepsTheLearnedState() {
        GuiOptions o = options();
        o.speed = 0;
        MainWindow window(o, paperMaze(), QString());
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QCOMPARE(window.arenaView()->tool(), MazeTool::None);
        auto* look = window.findChild<QAction*>(QStringLiteral("tool-look"));
        auto* obstacles = window.findChild<QAction*>(QStringLiteral("tool-obstacles"));
        QVERIFY(look && obstacles);
        QVERIFY(look->isChecked());
        ExperimentConfig c = window.controls()->config();
        c.trials = 1;
        window.controls()->setConfig(c);
        window.startOrResume();
        QTRY_COMPARE_WITH_TIMEOUT(gridOf(window).state(), EngineState::Finished, 30000);
        QTRY_VERIFY(window.arenaView()->team() &&
                    window.arenaView()->team()->state == EngineState::Finished);
        const TeamSnapshotPtr learned = window.arenaView()->team();
        const bool anyArrow =
            std::any_of(learned->robots[0].arrows.begin(), learned->robots[0].arrows.end(),
                        [](std::int8_t a) { return a != kNoArrow; });
        QVERIFY(anyArrow);

        // A stray click with the default tool: nothing changes.
        const Maze before = window.document().maze();
        const Cell free{1, 1};
        QVERIFY(!before.isObstacle(free) && before.goal() != free);
        const auto centre = [&](Cell cell) { return cellCentre(window, cell); };
        QTest::mouseClick(window.arenaView(), Qt::LeftButton, {}, centre(free));
        QVERIFY(window.document().maze() == before);
        QCOMPARE(window.arenaView()->team(), learned);
        QVERIFY(!window.document().modified());

        // A deliberate obstacle: the learned picture is hidden, kept, and the banner says so.
        obstacles->trigger();
        QCOMPARE(window.arenaView()->tool(), MazeTool::Obstacle);
        QTest::mouseClick(window.arenaView(), Qt::LeftButton, {}, centre(free));
        QVERIFY(window.document().maze().isObstacle(free));
        QVERIFY(!window.arenaView()->team());
        QCOMPARE(window.hiddenLearnedState(), learned);
        QVERIFY(window.banner()->isActive(WindowCause::LearnedKept));
        QVERIFY2(window.banner()->text().contains(QStringLiteral("kept")),
                 qPrintable(window.banner()->text()));
        // Undo: the maze and the arrows are back.
        window.document().undoStack()->undo();
        QVERIFY(window.document().maze() == before);
        QCOMPARE(window.arenaView()->team(), learned);
        QVERIFY(!window.hiddenLearnedState());
        QVERIFY(!window.banner()->isActive(WindowCause::LearnedKept));
    }

    // File ▸ Open the session folder (issue 27: "does nothing visible without a file manager"):
    // before a run it says nothing is recorded yet; where nothing can open a folder it says where
    // the folder is and copies it; with a file manager it only opens it.
    void openingTheSessionFolderSaysWhereItIsWhereNothingCanOpenIt() {
        GuiOptions o = options();
        o.recordDir = tmp_.filePath(QStringLiteral("open-folder-session"));
        MainWindow window(o, paperMaze(), QString());
        QStringList opened;
        bool canOpen = false;
        window.setOpenFolder([&](const QString& folder) {
            opened << folder;
            return canOpen;
        });
        QAction* open = nullptr;
        for (QAction* a : window.findChildren<QAction*>())
            if (a->text() == QStringLiteral("Open the session &folder")) open = a;
        QVERIFY(open);
        open->trigger();
        QVERIFY(opened.isEmpty()); // nothing recorded yet: nothing to open
        QVERIFY2(
            window.statusBar()->currentMessage().startsWith(QStringLiteral("Nothing recorded yet")),
            qPrintable(window.statusBar()->currentMessage()));
        QVERIFY(QDir().mkpath(o.recordDir));
        QApplication::clipboard()->clear();
        open->trigger();
        QCOMPARE(opened, QStringList{o.recordDir});
        QCOMPARE(QApplication::clipboard()->text(), o.recordDir);
        QVERIFY2(window.statusBar()->currentMessage().contains(
                     QStringLiteral("No file manager to open it: the session folder is %1")
                         .arg(o.recordDir)),
                 qPrintable(window.statusBar()->currentMessage()));
        canOpen = true;
        QApplication::clipboard()->clear();
        window.statusBar()->clearMessage();
        open->trigger();
        QCOMPARE(opened.size(), 2);
        QVERIFY(QApplication::clipboard()->text().isEmpty());
        QVERIFY(window.statusBar()->currentMessage().isEmpty());
    }

    // Readable (issue 27): a status message in full in the bar's tooltip and in the Messages log;
    // the session folder shown with a Copy button; trial progress and an end-of-run summary; a
    // Help menu with the keys (the E-STOP key among them) and an About box.
    void messagesProgressSummaryAndHelpAreReadable() {
        QCoreApplication::setApplicationVersion(QStringLiteral("9.8.7"));
        GuiOptions o = options();
        o.speed = 0;
        MainWindow window(o, paperMaze(), QString());
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        auto* folder = window.findChild<QLineEdit*>(QStringLiteral("session-folder"));
        auto* copy = window.findChild<QPushButton*>(QStringLiteral("session-folder-copy"));
        QVERIFY(folder && copy);
        QCOMPARE(folder->text(), QDir::toNativeSeparators(o.recordDir));
        QApplication::clipboard()->clear();
        QTest::mouseClick(copy, Qt::LeftButton);
        QCOMPARE(QApplication::clipboard()->text(), o.recordDir);

        ExperimentConfig c = window.controls()->config();
        c.trials = 2;
        window.controls()->setConfig(c);
        QSignalSpy states(&gridOf(window), &GridBackend::stateChanged);
        window.startOrResume();
        // The start message names the whole folder: cut in the bar, whole in its tooltip and log.
        const QString started = QStringLiteral("Run 1 started; recording into %1").arg(o.recordDir);
        QTRY_VERIFY2(window.statusBar()->toolTip().contains(started),
                     qPrintable(window.statusBar()->toolTip()));
        QVERIFY2(window.messagesLog().contains(started), qPrintable(window.messagesLog()));
        QTRY_COMPARE_WITH_TIMEOUT(gridOf(window).state(), EngineState::Finished, 30000);
        QTRY_COMPARE(window.statusFields()->progressText(), QStringLiteral("all 2 trials done"));
        QVERIFY(window.banner()->isActive(WindowCause::RunSummary));
        const QString summary = window.banner()->text();
        QVERIFY2(summary.contains(QStringLiteral("Run 1 finished: 2 trials × 2 robots, 8 legs")),
                 qPrintable(summary));
        QVERIFY2(summary.contains(QStringLiteral("mean steps per leg by trial: 1: ")) &&
                     summary.contains(QStringLiteral(", 2: ")),
                 qPrintable(summary));
        QVERIFY(summary.contains(o.recordDir));
        QVERIFY(window.messagesLog().contains(QStringLiteral("Run 1 finished")));
        // A new run clears the summary and counts from trial 1.
        c.trials = 50;
        window.controls()->setConfig(c);
        window.controls()->setTicksPerSecond(20);
        gridOf(window).setTicksPerSecond(20); // slow: the run is still going when it is stopped
        window.startOrResume();
        QVERIFY(waitForState(states, EngineState::Running));
        QVERIFY(!window.banner()->isActive(WindowCause::RunSummary));
        QTRY_VERIFY(window.statusFields()->progressText().startsWith(QStringLiteral("trial ")) &&
                    window.statusFields()->progressText().endsWith(QStringLiteral(" of 50")));
        gridOf(window).stop();
        QVERIFY(waitForState(states, EngineState::Stopped));
        QTRY_VERIFY(window.banner()->text().contains(QStringLiteral("Run 2 stopped")));

        // Help ▸ Keyboard shortcuts lists the E-STOP keys and the menus' keys.
        auto* keys = window.findChild<QAction*>(QStringLiteral("action-shortcuts"));
        auto* about = window.findChild<QAction*>(QStringLiteral("action-about"));
        auto* help = window.findChild<QMenu*>(QStringLiteral("menu-help"));
        QVERIFY(keys && about && help);
        QVERIFY(help->actions().contains(keys) && help->actions().contains(about));
        keys->trigger();
        auto* dialog = window.findChild<QDialog*>(QStringLiteral("shortcuts-dialog"));
        QVERIFY(dialog);
        QTRY_VERIFY(dialog->isVisible());
        auto* table = dialog->findChild<QTableWidget*>(QStringLiteral("shortcuts-table"));
        QVERIFY(table);
        QStringList rows;
        for (int r = 0; r < table->rowCount(); ++r)
            rows << table->item(r, 0)->text() + QStringLiteral(" = ") + table->item(r, 1)->text();
        const QString all = rows.join('\n');
        QVERIFY2(all.contains(QStringLiteral("F12 = E-STOP")), qPrintable(all));
        QVERIFY2(all.contains(QStringLiteral("Esc = E-STOP too, unless a menu")), qPrintable(all));
        QVERIFY2(all.contains(QStringLiteral("F5 = Run ▸ Start / resume")), qPrintable(all));
        QVERIFY2(all.contains(QStringLiteral("F8 = Run ▸ Stop")), qPrintable(all));
        QVERIFY2(all.contains(QStringLiteral("Ctrl+Z = Edit ▸ Undo")), qPrintable(all));
        dialog->close();
        // Help ▸ About: the version and the paper.
        about->trigger();
        QMessageBox* box = nullptr;
        QTRY_VERIFY((box = window.findChild<QMessageBox*>(QStringLiteral("about-box"))) &&
                    box->isVisible());
        QVERIFY(box->text().contains(QStringLiteral("coopdyna 9.8.7")));
        QVERIFY(box->text().contains(
            QStringLiteral("Cooperative learning and planning for multiple robots")));
        box->close();
    }

    // A maze that marks homes for N robots sets Robots to N when it is opened (issue 27: an 8-home
    // maze left Robots at 2); one with only S keeps the number. One heat-map selector drives the
    // world models and the arena (there were two, with different words).
    void aMazesHomesSetTheRobotsAndOneHeatMapSelectorDrivesBothViews() {
        MainWindow window(options(), paperMaze(), QString());
        window.show();
        QCOMPARE(window.controls()->config().robots, 2);
        QFile f(tmp_.filePath(QStringLiteral("four-homes.maze")));
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("; cell: 0.25\nS234....\n........\n.......G\n");
        f.close();
        QVERIFY(window.openMazeFile(f.fileName()));
        QCOMPARE(window.controls()->config().robots, 4);
        QCOMPARE(window.controls()->config().mode, ExperimentMode::Cooperative);
        QVERIFY2(window.messagesLog().contains(QStringLiteral("Robots is now 4 (was 2)")),
                 qPrintable(window.messagesLog()));
        auto* focus = window.findChild<QComboBox*>(QStringLiteral("arrows-of"));
        QVERIFY(focus);
        QVERIFY(focus->findData(4) >= 0); // robot 4's arrows can be chosen
        // Only S: the maze does not say how many; the number stays.
        QVERIFY(window.openMazeFile(QStringLiteral(COOPDYNA_MAZE_DIR "/figure1-4x4.maze")));
        QCOMPARE(window.controls()->config().robots, 4);

        // One selector of the heat map in the whole window.
        int selectors = 0;
        for (const QComboBox* box : window.findChildren<QComboBox*>())
            for (int i = 0; i < box->count(); ++i)
                if (box->itemText(i).contains(QStringLiteral("leg"), Qt::CaseInsensitive)) {
                    ++selectors;
                    break;
                }
        QCOMPARE(selectors, 1);
        auto* models = window.findChild<WorldModelsPanel*>();
        QVERIFY(models);
        QVERIFY(models->findChildren<QComboBox*>().isEmpty());
        auto* heat = window.findChild<QComboBox*>(QStringLiteral("heat-map"));
        QVERIFY(heat);
        QCOMPARE(models->heatMap(), std::optional<Leg>(Leg::Forward));
        auto* arenaHeat = window.findChild<QAction*>(
            QStringLiteral("layer-%1").arg(static_cast<unsigned>(ArenaLayer::EvaluationHeatMap)));
        QVERIFY(arenaHeat);
        arenaHeat->setChecked(true);
        heat->setCurrentIndex(heat->findText(QStringLiteral("back leg V (home)")));
        QCOMPARE(models->heatMap(), std::optional<Leg>(Leg::Back));
        QCOMPARE(window.arenaView()->heatMapLeg(), Leg::Back);
        QVERIFY(window.arenaView()->layers().testFlag(ArenaLayer::EvaluationHeatMap));
        heat->setCurrentIndex(heat->findText(QStringLiteral("none")));
        QCOMPARE(models->heatMap(), std::nullopt);
        QVERIFY(!window.arenaView()->layers().testFlag(ArenaLayer::EvaluationHeatMap));
        QVERIFY(!arenaHeat->isChecked());
        arenaHeat->setChecked(true); // the arena's heat map on again: a leg is chosen for it
        QCOMPARE(heat->currentText(), QStringLiteral("forward leg V (to the goal)"));
        QCOMPARE(models->heatMap(), std::optional<Leg>(Leg::Forward));
    }

    // Quit and Stop during a run, and a new Start after a run that was stopped, ask first (issue
    // 27: Ctrl+Q quit at once, Stop and Start discarded a run without asking); a "no" changes
    // nothing; E-STOP never asks; a Start after a finished run does not ask.
    void quitStopAndANewStartAskBeforeARunIsLost() {
        GuiOptions o = options();
        o.speed = 20; // slow: the run is still going when it is stopped
        MainWindow window(o, paperMaze(), QString());
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QStringList asked;
        bool answer = false;
        window.setConfirm([&](const QString& title, const QString& text) {
            asked << title + QStringLiteral(" | ") + text;
            return answer;
        });
        QSignalSpy states(&gridOf(window), &GridBackend::stateChanged);
        QSignalSpy runs(&gridOf(window), &GridBackend::runStarted);
        // The commands the window sends to the worker, counted as they are sent (synchronously).
        QSignalSpy starts(&gridOf(window), &GridBackend::startRequested);
        QSignalSpy stops(&gridOf(window), &GridBackend::stopRequested);
        window.startOrResume(); // nothing to lose yet: no question
        QVERIFY(waitForState(states, EngineState::Running));
        QCOMPARE(asked.size(), 0);

        // Stop: asked; "no" keeps the run going.
        window.stop();
        QCOMPARE(asked.size(), 1);
        QVERIFY2(asked.last().contains(QStringLiteral("Stop run 1")), qPrintable(asked.last()));
        QVERIFY(asked.last().contains(QStringLiteral("Resume session")));
        QCOMPARE(stops.count(), 0); // no stop was sent
        QCOMPARE(gridOf(window).state(), EngineState::Running);
        // Quit: asked; "no" keeps the window and the run.
        QVERIFY(!window.close());
        QCOMPARE(asked.size(), 2);
        QVERIFY2(asked.last().startsWith(QStringLiteral("Quit during a run?")),
                 qPrintable(asked.last()));
        QVERIFY(window.isVisible());
        QCOMPARE(stops.count(), 0);
        QCOMPARE(gridOf(window).state(), EngineState::Running);
        // Stop: "yes" stops it.
        answer = true;
        window.stop();
        QCOMPARE(asked.size(), 3);
        QCOMPARE(stops.count(), 1);
        QVERIFY(waitForState(states, EngineState::Stopped));

        // A new Start after a stopped run: asked; "no" starts nothing.
        answer = false;
        window.startOrResume();
        QCOMPARE(asked.size(), 4);
        QVERIFY2(asked.last().contains(QStringLiteral("Run 1 ended before its last trial")),
                 qPrintable(asked.last()));
        QCOMPARE(starts.count(), 1); // no start was sent
        QCOMPARE(gridOf(window).state(), EngineState::Stopped);
        answer = true;
        window.startOrResume();
        QCOMPARE(asked.size(), 5);
        QCOMPARE(starts.count(), 2);
        QVERIFY(waitForState(states, EngineState::Running));
        QTRY_COMPARE(runs.count(), 2);

        // E-STOP never asks; it holds run 2, which Stop ends (a held run is a run: asked, yes).
        window.emergencyStop();
        QVERIFY(waitForState(states, EngineState::EmergencyStopped));
        QCOMPARE(asked.size(), 5);
        QVERIFY(window.emergencyStopLatched());
        window.stop();
        QCOMPARE(asked.size(), 6);
        QVERIFY(waitForState(states, EngineState::Stopped));

        // After a finished run a new Start does not ask, nor does Quit.
        ExperimentConfig c = window.controls()->config();
        c.trials = 1;
        window.controls()->setConfig(c);
        window.startOrResume(); // after a stopped run: asked (yes)
        QCOMPARE(asked.size(), 7);
        gridOf(window).setTicksPerSecond(0);
        QTRY_COMPARE_WITH_TIMEOUT(gridOf(window).state(), EngineState::Finished, 30000);
        window.startOrResume();
        QCOMPARE(asked.size(), 7);
        QCOMPARE(starts.count(), 4);
        QTRY_COMPARE_WITH_TIMEOUT(runs.count(), 4, 30000);
        const auto finishedRuns = [&] {
            return std::count_if(states.begin(), states.end(), [](const QList<QVariant>& a) {
                return a.at(0).value<EngineState>() == EngineState::Finished;
            });
        };
        QTRY_COMPARE_WITH_TIMEOUT(finishedRuns(), 2, 30000); // run 4 finished too
        QVERIFY(window.close());
        QCOMPARE(asked.size(), 7);
    }

    // The default confirmation is a question box (an operator is asked): its Cancel keeps the run.
    void theDefaultConfirmationIsAQuestionBox() {
        GuiOptions o = options();
        o.screenshot.clear(); // an interactive session: it asks
        o.speed = 20;
        MainWindow window(o, paperMaze(), QString());
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QSignalSpy states(&gridOf(window), &GridBackend::stateChanged);
        window.startOrResume();
        QVERIFY(waitForState(states, EngineState::Running));
        QString shown;
        // Runs inside the box's own event loop, once it is up.
        QTimer::singleShot(0, &window, [&] {
            auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
            if (!box) return;
            shown = box->text();
            box->button(QMessageBox::Cancel)->click();
        });
        QSignalSpy stops(&gridOf(window), &GridBackend::stopRequested);
        window.stop();
        QVERIFY2(shown.contains(QStringLiteral("Stop run 1")), qPrintable(shown));
        QCOMPARE(stops.count(), 0);
        QCOMPARE(gridOf(window).state(), EngineState::Running);
        window.setConfirm([](const QString&, const QString&) { return true; });
        window.stop();
        QVERIFY(waitForState(states, EngineState::Stopped));
        window.setConfirm({});
    }

    // An earlier 8-robot grid run left trial/config with 8 robots; the rig's markers describe 2:
    // the rig opens with 2 robots and a notice that says what changed (not an error about markers),
    // and no error about the marker configuration.
    void oldSettingsThatDoNotFitTheRigAreAdjustedWithANotice() {
        {
            QSettings s;
            s.setValue(QStringLiteral("trial/config"),
                       QByteArray(R"({"mode":"cooperative","robots":8,"trials":5})"));
        }
        GuiOptions o = options();
        o.grid = false;
        MainWindow window(o, paperMaze(), QString());
        window.show();
        QCOMPARE(window.controls()->config().robots, 2);
        QVERIFY2(window.banner()->text().contains(QStringLiteral("had 8 robots")),
                 qPrintable(window.banner()->text()));
        QVERIFY(window.banner()->text().contains(QStringLiteral("now 2")));
        QTest::qWait(300);
        QVERIFY(!window.banner()->text().contains(QStringLiteral("marker configuration")));
        QSettings().remove(QStringLiteral("trial/config"));
    }

    // Every action the state refuses says why in the banner (Pause with nothing running, opening a
    // maze during a run; the greyed tools say it in their tooltips), and each refusal goes when the
    // state changes (it was about the state it was made in).
    void everyRefusedActionSaysWhyUntilTheStateChanges() {
        MainWindow window(options(), paperMaze(), QString());
        window.show();
        window.pause(); // nothing to pause
        QVERIFY(window.banner()->isActive(WindowCause::RefusedPause));
        QVERIFY2(window.banner()->text().contains(
                     QStringLiteral("Nothing to pause: no trial is running")),
                 qPrintable(window.banner()->text()));
        QSignalSpy states(&gridOf(window), &GridBackend::stateChanged);
        window.startOrResume();
        QVERIFY(waitForState(states, EngineState::Running));
        QVERIFY(!window.banner()->isActive(WindowCause::RefusedPause));
        const Maze before = window.document().maze();
        QVERIFY(!window.openMazeFile(QStringLiteral(COOPDYNA_MAZE_DIR "/figure1-4x4.maze")));
        QVERIFY(window.document().maze() == before);
        QVERIFY2(window.banner()->text().contains(
                     QStringLiteral("Cannot open a maze while a run is going: stop it first")),
                 qPrintable(window.banner()->text()));
        const auto lockedTools = [&window] {
            int n = 0;
            for (const QAction* a : window.findChildren<QAction*>())
                n += a->toolTip().contains(QStringLiteral("locked while a run is going: stop it"))
                         ? 1
                         : 0;
            return n;
        };
        QCOMPARE(lockedTools(), 1); // the home tool (obstacles, erase and goal stay, issue 29)
        int runTools = 0;
        for (const QAction* a : window.findChildren<QAction*>())
            runTools += a->toolTip().contains(QStringLiteral("during a run: takes effect at the "
                                                             "next decision"))
                            ? 1
                            : 0;
        QCOMPARE(runTools, 3);
        window.stop();
        QVERIFY(waitForState(states, EngineState::Stopped));
        QVERIFY(!window.banner()->isActive(WindowCause::RefusedOpen));
        QCOMPARE(lockedTools(), 0);
        QVERIFY(window.openMazeFile(QStringLiteral(COOPDYNA_MAZE_DIR "/figure1-4x4.maze")));
    }

    // More robots than the rig has markers for: the banner names the limit and the remedies, Start
    // is refused the same way, and the line goes on the grid executor, where it does not apply.
    void moreRobotsThanTheRigsMarkersNameTheRemediesButNotOnTheGrid() {
        GuiOptions o = options();
        o.grid = false;
        MainWindow window(o, paperMaze(), QString());
        window.show();
        QVERIFY(window.session().traits().sessionKind == coopdyna::SessionKind::Rig);
        ExperimentConfig c = window.controls()->config();
        c.robots = 3;
        window.controls()->setConfig(c);
        QTRY_VERIFY(window.banner()->isActive(WindowCause::RigMarkers));
        const QString text = window.banner()->text();
        QVERIFY2(text.contains(QStringLiteral("markers describe 2 robots, not 3")) &&
                     text.contains(QStringLiteral("--robots-config")) &&
                     text.contains(QStringLiteral("fast (grid)")),
                 qPrintable(text));
        window.startOrResume();
        QCOMPARE(rigOf(window).state(), EngineState::Idle);
        window.controls()->setRunner(TrialControlsPanel::Runner::Grid);
        QVERIFY(!window.banner()->isActive(WindowCause::RigMarkers));
        QSignalSpy states(&gridOf(window), &GridBackend::stateChanged);
        window.startOrResume(); // the grid has no markers
        QVERIFY(waitForState(states, EngineState::Running));
        window.stop();
        QVERIFY(waitForState(states, EngineState::Stopped));
        window.controls()->setRunner(TrialControlsPanel::Runner::Rig);
        QVERIFY(window.banner()->isActive(WindowCause::RigMarkers));
    }

    // A robots file that cannot be read is a start error: it is shown in the window (not only on
    // the console), naming the file.
    void aBadRobotsFileIsShownInTheWindow() {
        QFile f(tmp_.filePath(QStringLiteral("bad-robots.json")));
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write("{ \"physics\": ");
        f.close();
        GuiOptions o = options();
        o.robotsConfig = f.fileName();
        MainWindow window(o, paperMaze(), QString());
        window.show();
        QVERIFY(window.banner()->isActive(WindowCause::RobotsConfig));
        QVERIFY2(window.banner()->isVisible() &&
                     window.banner()->text().contains(QStringLiteral("bad-robots.json")),
                 qPrintable(window.banner()->text()));
    }

    void cleanupTestCase() { QSettings().clear(); }
};

QTEST_MAIN(MainWindowTest)
#include "MainWindowTest.moc"
