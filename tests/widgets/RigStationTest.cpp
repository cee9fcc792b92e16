// The operator station on the simulated rig: camera mode with the overlay, click-to-calibrate,
// E-STOP to the rig, faults in the banner, and an event-loop latency probe on the UI thread
// throughout.
// Over 600 lines because every slot drives the same window fixture on the simulated rig (camera,
// calibration, faults, rates, maze edits, the recording for replay).
#include "ArenaView.h"
#include "MainWindow.h"
#include "NoticeBanner.h"
#include "RobotsTableModel.h"
#include "StationCameraPoseSource.h"
#include "StatusFields.h"
#include "TrialControlsPanel.h"
#include "WindowBackends.h"
#include "files/MazeFile.h"
#include "files/SessionEventLog.h"
#include "support/EventLoopProbe.h"
#include "support/FileBytes.h"
#include "support/RecordingVerify.h"
#include "support/TestSettings.h"
#include "vision/CalibrationFile.h"

#include <QDir>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QLabel>
#include <QLayout>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <algorithm>
#include <vector>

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

class RigStationTest : public QObject {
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

    void opensOnTheSimulatedRigInCameraMode() {
        MainWindow window(options(), paperMaze(), QString());
        window.show();
        // The simulated rig's clock can be scaled (the hardware rig's cannot).
        QVERIFY(window.controls()->rigTimeScaleBox()->isVisibleTo(window.controls()));
        // Stopped, the robots table shows stopped robots (issue 27: it kept the last drive).
        window.startOrResume();
        QVERIFY(waitForState(rigOf(window), EngineState::Running));
        QTRY_VERIFY_WITH_TIMEOUT(window.arenaView()->team() &&
                                     window.arenaView()->team()->state == EngineState::Running &&
                                     window.arenaView()->team()->robots[0].posesPerSecond,
                                 10000);
        window.stop();
        QVERIFY(waitForState(rigOf(window), EngineState::Stopped));
        QTRY_VERIFY_WITH_TIMEOUT(window.arenaView()->team()->state == EngineState::Stopped, 5000);
        for (int row = 0; row < window.robotsModel()->rowCount(); ++row) {
            QCOMPARE(window.robotsModel()->index(row, RobotsTableModel::Command).data().toString(),
                     QStringLiteral("stop"));
            QCOMPARE(window.robotsModel()->index(row, RobotsTableModel::Rate).data().toString(),
                     QStringLiteral("—"));
        }
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QVERIFY(window.session().traits().sessionKind == coopdyna::SessionKind::Rig);
        // The camera shows the arena before a run, with the overlay through the camera's
        // calibration.
        QTRY_VERIFY_WITH_TIMEOUT(!window.arenaView()->cameraFrame().isNull(), 10000);
        QVERIFY(window.arenaView()->cameraMode());
        QCOMPARE(window.arenaView()->cameraFrame().width(), kStationCameraWidth);

        window.startOrResume();
        QVERIFY(waitForState(rigOf(window), EngineState::Running));
        // Tracked poses arrive: every robot is seen, on the floor near its home cell's centre at
        // first.
        QTRY_VERIFY_WITH_TIMEOUT(
            window.arenaView()->team() && window.arenaView()->team()->rig &&
                window.arenaView()->team()->robots.size() == 2 &&
                std::all_of(window.arenaView()->team()->robots.begin(),
                            window.arenaView()->team()->robots.end(),
                            [](const RobotSnapshot& r) { return r.tracked && *r.tracked; }),
            10000);
        const TeamSnapshotPtr team = window.arenaView()->team();
        for (const RobotSnapshot& r : team->robots) {
            QVERIFY(r.groundPose.has_value());
            QVERIFY(r.linkUp && *r.linkUp);
            const double s = team->maze.cellSide();
            QVERIFY(r.groundPose->x > 0 && r.groundPose->x < team->maze.cols() * s);
            QVERIFY(r.groundPose->y > 0 && r.groundPose->y < team->maze.rows() * s);
        }
        // Robots move: some command other than stop is sent within a few seconds.
        QTRY_VERIFY_WITH_TIMEOUT(
            std::any_of(window.arenaView()->team()->robots.begin(),
                        window.arenaView()->team()->robots.end(),
                        [](const RobotSnapshot& r) { return r.lastCommand != "stop"; }),
            10000);
        QTRY_VERIFY_WITH_TIMEOUT(window.arenaView()->team()->cameraFps > 1.0, 5000);
    }

    // recording.log (issue 30): a run on the simulated rig, paused and stopped from the window, is
    // re-derived decision by decision from what was recorded (with the poses the tracker saw).
    void aSimulatedRigSessionIsRecordedForReplay() {
        GuiOptions o = options();
        MainWindow window(o, paperMaze(), QString());
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        window.startOrResume();
        QVERIFY(waitForState(rigOf(window), EngineState::Running));
        QTRY_VERIFY_WITH_TIMEOUT(
            window.arenaView()->team() && window.arenaView()->team()->tick >= 4, 30000);
        window.pause();
        QVERIFY(waitForState(rigOf(window), EngineState::Paused));
        window.stop();
        QVERIFY(waitForState(rigOf(window), EngineState::Stopped));
        coopdyna::testing::RecordingCheck check;
        QTRY_VERIFY_WITH_TIMEOUT((rigOf(window).flushRecording(),
                                  check = coopdyna::testing::verifySession(o.recordDir),
                                  check.problem.isEmpty() && check.decisions >= 4),
                                 5000);
        QVERIFY2(check.problem.isEmpty(), qPrintable(check.problem));
        QCOMPARE(check.runs, 1);
        QFile log(QDir(o.recordDir).filePath(QStringLiteral("recording.log")));
        QVERIFY(log.open(QIODevice::ReadOnly));
        const QByteArray text = log.readAll();
        QVERIFY(text.startsWith("coopdyna-recording 1\nrun 1 rig {"));
        QVERIFY(text.contains("\nq ")); // the tracked poses
    }

    void fourClicksAtTheProjectedCornersGiveTheCamerasHomography() {
        MainWindow window(options(), paperMaze(), QString());
        window.resize(1280, 860);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        ArenaView* arena = window.arenaView();
        QTRY_VERIFY_WITH_TIMEOUT(!arena->cameraFrame().isNull(), 10000);
        window.beginCalibration();
        QVERIFY(window.calibrationSession());
        QVERIFY(arena->calibrating());
        const Maze maze = paperMaze();
        const PlaneHomography truth = stationCameraHomography(maze);
        const auto corners = mazeOuterCornersGround(maze);
        for (int i = 0; i < 4; ++i) {
            QCOMPARE(window.calibrationSession()->cornersClicked(), i);
            QVERIFY(window.calibrationSession()->prompt().contains(
                QStringLiteral("corner %1 of 4").arg(i + 1)));
            const auto image = truth.toImage(corners[static_cast<std::size_t>(i)]);
            QVERIFY(image);
            const QPointF widget = arena->imageToWidget().map(QPointF(image->x(), image->y()));
            QTest::mouseClick(arena, Qt::LeftButton, Qt::NoModifier, widget.toPoint());
        }
        QCOMPARE(window.calibrationSession()->cornersClicked(), 4);
        const auto& fit = window.calibrationSession()->fit();
        QVERIFY2(fit.has_value(), qPrintable(window.calibrationSession()->fitError()));
        // Clicks land on whole widget pixels: the fit agrees with the camera's true map to within a
        // few millimetres everywhere on the maze.
        const double side = maze.cellSide();
        for (int r = 0; r <= maze.rows(); ++r) {
            for (int c = 0; c <= maze.cols(); ++c) {
                const Eigen::Vector2d ground(c * side, r * side);
                const auto px = truth.toImage(ground);
                const auto back = fit->homography.toGround(*px);
                QVERIFY(back);
                QVERIFY2((*back - ground).norm() < 0.006,
                         qPrintable(QStringLiteral("corner (%1,%2) off by %3 m")
                                        .arg(r)
                                        .arg(c)
                                        .arg((*back - ground).norm())));
            }
        }
        // An extra click snaps to the nearest grid corner and keeps the fit.
        const auto extra = truth.toImage(Eigen::Vector2d(2 * side, 3 * side));
        QTest::mouseClick(arena, Qt::LeftButton, Qt::NoModifier,
                          arena->imageToWidget().map(QPointF(extra->x(), extra->y())).toPoint());
        QCOMPARE(window.calibrationSession()->pairs().size(), std::size_t(5));
        QVERIFY((window.calibrationSession()->pairs().back().ground -
                 Eigen::Vector2d(2 * side, 3 * side))
                    .norm() < 1e-9);
        QVERIFY(window.calibrationSession()->fit()->rmsPx < 2.0);

        QVERIFY(window.acceptCalibration());
        QVERIFY(!arena->calibrating());
        QVERIFY(window.calibration().has_value());
        // Saved with the session, and the saved file gives the same map.
        const CalibrationLoad saved =
            loadCalibrationFile(QDir(tmp_.filePath(QStringLiteral("session-%1").arg(session_)))
                                    .filePath("calibration.json"));
        QVERIFY2(saved.calibration.has_value(), saved.error.c_str());
        QVERIFY((saved.calibration->homography.imageToGround() -
                 window.calibration()->homography.imageToGround())
                    .norm() < 1e-9);
        QVERIFY(arena->cameraMode());
    }

    // Calibration says what it knows (issue 27): four points fit exactly, so the bar says so and
    // asks for more instead of "RMS 0.00 px"; the bar keeps its height between clicks, so the
    // camera image does not move; "Redo last point" takes back the last point only; "Start over"
    // forgets them all.
    void calibrationSaysWhatItKnowsAndRedoTakesBackTheLastPoint() {
        MainWindow window(options(), paperMaze(), QString());
        window.resize(1280, 860);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        ArenaView* arena = window.arenaView();
        QTRY_VERIFY_WITH_TIMEOUT(!arena->cameraFrame().isNull(), 10000);
        window.beginCalibration();
        QVERIFY(window.calibrationSession());
        auto* info = window.findChild<QLabel*>(QStringLiteral("calibration-info"));
        auto* redo = window.findChild<QPushButton*>(QStringLiteral("calibration-redo"));
        auto* restart = window.findChild<QPushButton*>(QStringLiteral("calibration-restart"));
        QVERIFY(info && redo && restart);
        const auto settle = [&] {
            window.centralWidget()->layout()->activate();
            return std::make_pair(arena->geometry(), arena->imageToWidget());
        };
        const auto still = settle();
        const Maze maze = paperMaze();
        const PlaneHomography truth = stationCameraHomography(maze);
        const auto corners = mazeOuterCornersGround(maze);
        const auto click = [&](Eigen::Vector2d ground) {
            const auto image = truth.toImage(ground);
            QVERIFY(image);
            QTest::mouseClick(
                arena, Qt::LeftButton, Qt::NoModifier,
                arena->imageToWidget().map(QPointF(image->x(), image->y())).toPoint());
        };
        for (int i = 0; i < 4; ++i) {
            click(corners[static_cast<std::size_t>(i)]);
            QCOMPARE(settle(), still); // the image stays where it was
        }
        QVERIFY(window.calibrationSession()->exactFit());
        QVERIFY2(info->text().contains(QStringLiteral(
                     "Exact fit: 4 points determine the homography; add points to estimate "
                     "the error")),
                 qPrintable(info->text()));
        QVERIFY2(!info->text().contains(QStringLiteral("RMS")), qPrintable(info->text()));
        // A fifth point: now there is an error to estimate.
        const double side = maze.cellSide();
        click(Eigen::Vector2d(2 * side, 3 * side));
        QCOMPARE(settle(), still);
        QCOMPARE(window.calibrationSession()->pairs().size(), std::size_t(5));
        QVERIFY(!window.calibrationSession()->exactFit());
        QVERIFY2(info->text().contains(QStringLiteral("5 points, RMS")), qPrintable(info->text()));
        QVERIFY(info->text().contains(QStringLiteral("Residuals (px)")));

        // Redo: the last point only, twice.
        QTest::mouseClick(redo, Qt::LeftButton);
        QCOMPARE(window.calibrationSession()->pairs().size(), std::size_t(4));
        QVERIFY(window.calibrationSession()->exactFit());
        QCOMPARE(settle(), still);
        QTest::mouseClick(redo, Qt::LeftButton);
        QCOMPARE(window.calibrationSession()->cornersClicked(), 3);
        QVERIFY(window.calibrationSession()->prompt().contains(QStringLiteral("corner 4 of 4")));
        QVERIFY(!window.acceptCalibration()); // no fit: nothing accepted
        QCOMPARE(settle(), still);
        click(corners[3]);
        QVERIFY(window.calibrationSession()->exactFit());
        // Start over: every point goes.
        QTest::mouseClick(restart, Qt::LeftButton);
        QCOMPARE(window.calibrationSession()->cornersClicked(), 0);
        QVERIFY(window.calibrationSession()->prompt().contains(QStringLiteral("corner 1 of 4")));
        QCOMPARE(settle(), still);
        for (int i = 0; i < 4; ++i)
            click(corners[static_cast<std::size_t>(i)]);
        QVERIFY(window.acceptCalibration());
        QVERIFY(window.calibration().has_value());
        QCOMPARE(window.calibration()->pairs.size(), std::size_t(4));
    }

    void emergencyStopStopsTheRigAndTheUiStaysResponsive() {
        MainWindow window(options(), paperMaze(), QString());
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        coopdyna::testing::EventLoopProbe probe;
        QSignalSpy estop(&rigOf(window), &RigBackend::emergencyStopRequested);

        // 1. The sim rig runs.
        window.startOrResume();
        QVERIFY(waitForState(rigOf(window), EngineState::Running));
        probe.reset();
        coopdyna::testing::waitMs(1500);
        const double running = probe.maxHeldMs();
        const std::string runningWhy = probe.summary();

        // 2. The camera dies: the banner names it and the trial pauses (tracking lost).
        probe.reset();
        rigOf(window).setCameraGone(true);
        QTRY_VERIFY_WITH_TIMEOUT(window.banner()->text().contains(QStringLiteral("Camera gone")),
                                 5000);
        QTRY_VERIFY_WITH_TIMEOUT(window.arenaView()->team() &&
                                     window.arenaView()->team()->holds(RunCause::CameraGone) &&
                                     !*window.arenaView()->team()->robots.front().tracked,
                                 5000);
        const double cameraGone = probe.maxHeldMs();
        const std::string cameraGoneWhy = probe.summary();
        // The last frame stays, marked not live (issue 27), until frames come again.
        QVERIFY(!window.arenaView()->cameraLive());
        rigOf(window).setCameraGone(false);
        QTRY_VERIFY_WITH_TIMEOUT(window.arenaView()->team()->faults.empty(), 5000);
        QTRY_VERIFY_WITH_TIMEOUT(window.arenaView()->cameraLive(), 5000);

        // 3. E-STOP (Esc): the rig stops every robot at once.
        probe.reset();
        QTest::keyClick(&window, Qt::Key_Escape);
        QCOMPARE(estop.count(), 1); // synchronous, on the UI thread
        QVERIFY(waitForState(rigOf(window), EngineState::EmergencyStopped));
        QTRY_VERIFY_WITH_TIMEOUT(
            std::all_of(window.arenaView()->team()->robots.begin(),
                        window.arenaView()->team()->robots.end(),
                        [](const RobotSnapshot& r) { return r.lastCommand == "stop"; }),
            5000);
        coopdyna::testing::waitMs(300);
        const double emergency = probe.maxHeldMs();
        const std::string emergencyWhy = probe.summary();

        qInfo("UI event loop, longest held: running %.1f ms, camera gone %.1f ms, E-STOP %.1f ms",
              running, cameraGone, emergency);
        QVERIFY2(running < coopdyna::testing::kUiHeldLimitMs, runningWhy.c_str());
        QVERIFY2(cameraGone < coopdyna::testing::kUiHeldLimitMs, cameraGoneWhy.c_str());
        QVERIFY2(emergency < coopdyna::testing::kUiHeldLimitMs, emergencyWhy.c_str());

        // 4. The E-STOP latches (issue 27): the run is held, no decision is made; its release
        // continues the same run from the decision it stood at.
        QVERIFY(window.emergencyStopLatched());
        QTRY_VERIFY(window.arenaView()->team()->state == EngineState::EmergencyStopped);
        const long heldAt = window.arenaView()->team()->tick;
        coopdyna::testing::waitMs(400);
        QCOMPARE(window.arenaView()->team()->tick, heldAt);
        window.releaseEmergencyStop(); // asks; a --screenshot run has no operator: yes
        QVERIFY(waitForState(rigOf(window), EngineState::Running));
        QTRY_VERIFY_WITH_TIMEOUT(window.arenaView()->team()->tick > heldAt, 10000);
        QCOMPARE(window.arenaView()->team()->run, 1);
        rigOf(window).flushRecording();
        const QByteArray events =
            fileBytes(QDir(window.sessionDirectory()).filePath(QStringLiteral("events.log")));
        QVERIFY2(events.contains("paused cause=estop") && events.contains("resumed cause=estop"),
                 events.constData());
        window.stop();
    }

    // The rate column is each robot's own fresh-pose (closed-loop control) rate: a robot whose
    // marker is found in only one frame of three shows about a third of the other's rate.
    // Decisions come a few a second or fewer on a rig: their rate is counted over a long window
    // (issue 27: over half a second, 0.4 decisions/s read as 0 or 2), which the status says.
    void theDecisionRateIsCountedOverAWindowThatSaysItsLength() {
        GuiOptions o = options();
        o.timeScale = 1.0; // a decision every second or so
        MainWindow window(o, paperMaze(), QString());
        window.show();
        window.startOrResume();
        QVERIFY(waitForState(rigOf(window), EngineState::Running));
        const auto team = [&] { return window.arenaView()->team(); };
        QTRY_VERIFY_WITH_TIMEOUT(team() && team()->state == EngineState::Running &&
                                     team()->tick >= 3 && team()->rateWindowSeconds >= 2,
                                 30000);
        const TeamSnapshotPtr t = team();
        // Within the window (the whole trial so far, under 20 s): the rate times the window is
        // the decisions made, to within the one a snapshot may lag.
        QVERIFY(t->rateWindowSeconds <= 20.0);
        QVERIFY2(std::abs(t->ticksPerSecond * t->rateWindowSeconds - double(t->tick)) <= 1.5,
                 qPrintable(QStringLiteral("%1 decisions/s over %2 s, %3 decisions")
                                .arg(t->ticksPerSecond)
                                .arg(t->rateWindowSeconds)
                                .arg(t->tick)));
        const auto* rate = window.findChild<QLabel*>(QStringLiteral("status-rate"));
        QVERIFY(rate);
        QTRY_VERIFY(rate->toolTip().contains(QStringLiteral("over the last")));
        window.stop();
    }

    void rateColumnShowsEachRobotsOwnRate() {
        MainWindow window(options(), paperMaze(), QString());
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        rigOf(window).setTrackingDropout(2, 3);
        const auto rates = [&window]() -> std::pair<double, double> {
            const TeamSnapshotPtr t = window.arenaView()->team();
            if (!t || t->robots.size() != 2 || !t->robots[0].posesPerSecond ||
                !t->robots[1].posesPerSecond)
                return {0, 0};
            return {*t->robots[0].posesPerSecond, *t->robots[1].posesPerSecond};
        };
        // The idle preview tracks about 15 frames per second.
        QTRY_VERIFY_WITH_TIMEOUT(rates().first > 8 && rates().second > 0 &&
                                     rates().second < 0.55 * rates().first,
                                 10000);
        // The table shows the two rates, as numbers that differ the same way.
        RobotsTableModel* model = window.robotsModel();
        QCOMPARE(model->rowCount(), 2);
        const auto shown = [model](int row) {
            const QString text = model->index(row, RobotsTableModel::Rate).data().toString();
            bool ok = false;
            const double v = text.section(QLatin1Char(' '), 0, 0).toDouble(&ok);
            return ok && text.endsWith(QStringLiteral("poses/s")) ? v : -1.0;
        };
        QTRY_VERIFY_WITH_TIMEOUT(shown(0) > 8 && shown(1) > 0 && shown(1) < 0.55 * shown(0), 3000);
        // Restored, the rates come together again.
        rigOf(window).setTrackingDropout(2, 1);
        QTRY_VERIFY_WITH_TIMEOUT(rates().first > 8 &&
                                     std::abs(rates().second - rates().first) < 0.2 * rates().first,
                                 10000);
    }

    // With `--planning auto` each robot plans through the drive time: the planning column shows
    // its hypothetical steps per second, far more than K = 100 per decision would give (about
    // 100 x 7 decisions per wall second at time scale 20).
    void planningColumnShowsEachRobotsPlanningRateWithPlanningAuto() {
        GuiOptions o = options();
        o.timeScale = 20.0;
        o.planningAuto = true;
        MainWindow window(o, paperMaze(), QString());
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        RobotsTableModel* model = window.robotsModel();
        QCOMPARE(model->headerData(RobotsTableModel::Planning, Qt::Horizontal).toString(),
                 QStringLiteral("Planning"));
        window.startOrResume();
        QVERIFY(waitForState(rigOf(window), EngineState::Running));
        const auto rate = [&window](int robot) {
            const TeamSnapshotPtr t = window.arenaView()->team();
            if (!t || t->robots.size() != 2 || !t->robots[robot].planningPerSecond) return 0.0;
            return *t->robots[robot].planningPerSecond;
        };
        QTRY_VERIFY_WITH_TIMEOUT(rate(0) > 1e4 && rate(1) > 1e4, 20000);
        for (int row = 0; row < 2; ++row) {
            const QString text = model->index(row, RobotsTableModel::Planning).data().toString();
            QVERIFY2(text.endsWith(QStringLiteral("steps/s")), qPrintable(text));
        }
    }

    void lostLinkIsShownAndPausesTheTrial() {
        MainWindow window(options(), paperMaze(), QString());
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        window.startOrResume();
        QVERIFY(waitForState(rigOf(window), EngineState::Running));
        rigOf(window).setLinkCut(true);
        QTRY_VERIFY_WITH_TIMEOUT(
            window.banner()->text().contains(QStringLiteral("Radio link lost")), 5000);
        QTRY_VERIFY_WITH_TIMEOUT(window.arenaView()->team() &&
                                     window.arenaView()->team()->robots.front().linkUp &&
                                     !*window.arenaView()->team()->robots.front().linkUp,
                                 5000);
        QVERIFY(window.arenaView()->team()->holds(RunCause::LinkLost));
    }

    // On the rig, actions the state refuses say why: calibrating while a trial runs (the refusal
    // goes with the stop, it was about the running trial), and classic Dyna, which would put a
    // robot back home by hand.
    void refusalsOnTheRigSayWhyAndGoWithTheState() {
        MainWindow window(options(), paperMaze(), QString());
        window.show();
        QTRY_VERIFY_WITH_TIMEOUT(!window.arenaView()->cameraFrame().isNull(), 10000);
        window.startOrResume();
        QVERIFY(waitForState(rigOf(window), EngineState::Running));
        window.beginCalibration();
        QVERIFY(!window.calibrationSession());
        QVERIFY2(window.banner()->text().contains(QStringLiteral(
                     "Cannot calibrate while a trial runs on the rig: stop it (F8) first")),
                 qPrintable(window.banner()->text()));
        window.stop();
        QVERIFY(waitForState(rigOf(window), EngineState::Stopped));
        QVERIFY(!window.banner()->isActive(WindowCause::RefusedCalibrate));
        window.beginCalibration(); // now it opens
        QVERIFY(window.calibrationSession());
        window.cancelCalibration();

        ExperimentConfig c = window.controls()->config();
        c.mode = ExperimentMode::Dyna;
        c.robots = 1;
        window.controls()->setConfig(c);
        window.startOrResume();
        QTRY_VERIFY_WITH_TIMEOUT(window.banner()->isActive(RunCause::Setup), 5000);
        QVERIFY2(window.banner()->text().contains(QStringLiteral("classic Dyna")),
                 qPrintable(window.banner()->text()));
        QVERIFY(rigOf(window).state() != EngineState::Running);
    }

    // The camera gone and the radio lost together: the banner lists both, the state label names
    // both, the camera and control rates show none; each line goes when its cause clears, and the
    // label says running again once both have.
    void everyActiveFaultIsListedUntilItClears() {
        MainWindow window(options(), paperMaze(), QString());
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        StatusFields* status = window.statusFields();
        window.startOrResume();
        QVERIFY(waitForState(rigOf(window), EngineState::Running));
        QTRY_VERIFY_WITH_TIMEOUT(status->stateText() == QStringLiteral("running") &&
                                     status->cameraText().endsWith(QStringLiteral("fps")),
                                 5000);
        rigOf(window).setCameraGone(true);
        rigOf(window).setLinkCut(true);
        QTRY_VERIFY_WITH_TIMEOUT(
            window.banner()->text().contains(QStringLiteral("Camera gone")) &&
                window.banner()->text().contains(QStringLiteral("Radio link lost")),
            5000);
        QTRY_VERIFY_WITH_TIMEOUT(
            status->stateText().contains(QStringLiteral("camera gone")) &&
                status->stateText().contains(QStringLiteral("radio link lost")),
            5000);
        QVERIFY(status->stateText().startsWith(QStringLiteral("paused: ")));
        QVERIFY(!window.banner()->text().contains(QStringLiteral("Tracking lost"))); // same cause
        QTRY_VERIFY_WITH_TIMEOUT(status->cameraText() == QStringLiteral("camera —") &&
                                     status->controlText() == QStringLiteral("control —"),
                                 5000);
        rigOf(window).setLinkCut(false);
        QTRY_VERIFY_WITH_TIMEOUT(!window.banner()->text().contains(QStringLiteral("Radio link")),
                                 5000);
        QVERIFY(window.banner()->isVisible());
        QVERIFY(window.banner()->text().contains(QStringLiteral("Camera gone")));
        QCOMPARE(status->stateText(), QStringLiteral("paused: camera gone"));
        rigOf(window).setCameraGone(false);
        QTRY_VERIFY_WITH_TIMEOUT(!window.banner()->isVisible(), 5000);
        QTRY_VERIFY_WITH_TIMEOUT(status->stateText() == QStringLiteral("running"), 5000);
        QTRY_VERIFY_WITH_TIMEOUT(status->cameraText().endsWith(QStringLiteral("fps")), 5000);

        // events.log says the same by the typed causes' keys: each change of what holds the robots
        // (the most urgent first), the camera's fault and its end, then the operator's stop.
        window.stop();
        const QString log = QDir(window.sessionDirectory()).filePath(QStringLiteral("events.log"));
        using T = SessionEventType;
        const auto has = [](const std::vector<SessionEventLine>& lines, T type, RunCause cause) {
            return std::any_of(lines.begin(), lines.end(), [&](const SessionEventLine& l) {
                return l.event.type == type && l.event.cause == cause;
            });
        };
        QTRY_VERIFY_WITH_TIMEOUT(has(loadSessionEvents(log), T::Stopped, RunCause::OperatorStop),
                                 5000);
        const std::vector<SessionEventLine> lines = loadSessionEvents(log);
        std::vector<std::pair<T, std::optional<RunCause>>> seen;
        for (const SessionEventLine& l : lines)
            if (l.event.type == T::Paused || l.event.type == T::Resumed)
                if (l.event.cause != RunCause::TrackingLost) // the start's, before the first frame
                    seen.emplace_back(l.event.type, l.event.cause);
        const std::vector<std::pair<T, std::optional<RunCause>>> held = {
            {T::Paused, RunCause::LinkLost},
            {T::Paused, RunCause::CameraGone},
            {T::Resumed, RunCause::CameraGone}};
        QString got;
        for (const auto& [type, cause] : seen)
            got += QString::fromLatin1(sessionEventKey(type)) + ' ' +
                   QString::fromLatin1(runCauseKey(*cause)) + QStringLiteral("; ");
        // The camera may hold the robots before the link is cut, or the link first.
        QVERIFY2(seen == held ||
                     (seen.size() == 4 &&
                      seen.front() == std::pair{T::Paused, std::optional{RunCause::CameraGone}} &&
                      std::equal(held.begin(), held.end(), seen.begin() + 1)),
                 qPrintable(got));
        QVERIFY(has(lines, T::Fault, RunCause::CameraGone));
        QVERIFY(has(lines, T::Cleared, RunCause::CameraGone));
        QVERIFY(lines.front().event.type == T::Started);
        const SessionEventLine& stop = lines.back();
        QCOMPARE(stop.event.type, T::Stopped);
        QVERIFY(stop.event.text.startsWith(QStringLiteral("stopped at decision ")));
        QVERIFY(!stop.event.field(QStringLiteral("decision")).isEmpty());
    }

    // At time scale 20 the camera field counts the frames the window shows per wall second (at most
    // 30), not the rig's 300 a wall second; the rig's own rates are in a separate field, which goes
    // at time scale 1. Fields keep their width whatever the numbers.
    void ratesAreWallTimeAndRigTimeIsShownApart() {
        GuiOptions o = options();
        o.timeScale = 20.0;
        MainWindow window(o, paperMaze(), QString());
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        StatusFields* status = window.statusFields();
        window.startOrResume();
        QVERIFY(waitForState(rigOf(window), EngineState::Running));
        QTRY_VERIFY_WITH_TIMEOUT(status->rigTimeVisible() &&
                                     status->rigTimeText().startsWith(QStringLiteral("rig ×20")),
                                 5000);
        QTRY_VERIFY_WITH_TIMEOUT(status->cameraText().endsWith(QStringLiteral(" fps")), 5000);
        // Each reading is a wall-time rate of the frames the window was handed, or "—" for a
        // second without a frame (a slow machine, a sanitizer build): never the rig's 300. The
        // rig hands over at most one frame at a time, 30 a second; behind a busy UI thread (both
        // cores compiling) a late frame and the next one arrive close together, so one reading
        // can be a little over 30 (40 seen here): the typical reading (the median) is at most 35,
        // every reading far below the rig's rate.
        std::vector<double> readings;
        for (int i = 0; i < 10; ++i) {
            const QString text = status->cameraText();
            if (text != QStringLiteral("camera —")) {
                QVERIFY2(text.endsWith(QStringLiteral(" fps")), qPrintable(text));
                const double fps = text.section(' ', 1, 1).toDouble();
                QVERIFY2(fps > 0 && fps < 150, qPrintable(text));
                readings.push_back(fps);
            }
            coopdyna::testing::waitMs(100);
        }
        QVERIFY(!readings.empty());
        std::sort(readings.begin(), readings.end());
        QVERIFY2(
            readings[readings.size() / 2] <= 35,
            qPrintable(
                QStringLiteral("median camera rate %1 fps").arg(readings[readings.size() / 2])));
        auto* camera = window.findChild<QLabel*>(QStringLiteral("status-camera"));
        QVERIFY(camera);
        QVERIFY(camera->minimumWidth() >=
                camera->fontMetrics().horizontalAdvance(QStringLiteral("camera 99.9 fps")));
        window.controls()->setRigTimeScale(1.0);
        QTRY_VERIFY_WITH_TIMEOUT(!status->rigTimeVisible(), 5000);
    }

    void plannerChoiceReachesTheRun() {
        MainWindow window(options(), paperMaze(), QString());
        ExperimentConfig c = window.controls()->config();
        c.params.planner = "prioritized";
        window.controls()->setConfig(c);
        QCOMPARE(window.controls()->config().params.planner, "prioritized");
        window.startOrResume();
        QVERIFY(waitForState(rigOf(window), EngineState::Running));
        QFile params(QDir(tmp_.filePath(QStringLiteral("session-%1").arg(session_)))
                         .filePath("run-1-parameters.json"));
        QTRY_VERIFY_WITH_TIMEOUT(params.exists(), 5000);
        QVERIFY(params.open(QIODevice::ReadOnly));
        QVERIFY(params.readAll().contains("\"planner\": \"prioritized\""));
    }
};

QTEST_MAIN(RigStationTest)
#include "RigStationTest.moc"
