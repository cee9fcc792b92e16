// The operator station on the hardware path with no hardware: coopdyna-robotsim's pty (the serial
// radio) and MJPEG camera, its calibration file; frames, tracked robots and E-STOP to the radio.
// And a real MJPEG stream (read by cv::VideoCapture over HTTP) that ends mid-trial and comes back.
// Over 600 lines because every case shares this file's robotsim and stream helpers (startRobotsim,
// StreamRig) and one test binary, which runs alone (RUN_SERIAL); split them into tests/support
// before adding another case.
#include "ArenaView.h"
#include "MainWindow.h"
#include "NoticeBanner.h"
#include "RobotsTableModel.h"
#include "StatusFields.h"
#include "TrialControlsPanel.h"
#include "WindowBackends.h"
#include "files/MazeFile.h"
#include "radio/RadioCommandScheduler.h"
#include "radio/RadioFrameCodec.h"
#include "radio/RadioLink.h"
#include "rig/HardwareRig.h"
#include "rig/MjpegServer.h"
#include "rig/PtyRobotSimulator.h"
#include "support/EventLoopProbe.h"
#include "support/RecordingVerify.h"
#include "support/TestSettings.h"
#include "vision/CalibrationFile.h"
#include "vision/HomographyCalibration.h"
#include "vision/SimulatedCamera.h"

#include <QApplication>
#include <QDialog>
#include <QDir>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QProcess>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QThread>
#include <algorithm>
#include <cmath>
#include <mutex>
#include <optional>

using namespace coopdyna;

namespace {

const QString kMaze = QStringLiteral(COOPDYNA_MAZE_DIR "/paper-two-robots.maze");

std::optional<QString> nextLine(QProcess& p, int ms) {
    if (!QTest::qWaitFor([&] { return p.canReadLine() || p.waitForReadyRead(10); }, ms))
        return std::nullopt;
    return QString::fromUtf8(p.readLine()).trimmed();
}

// The trial settings for robotsim's one robot: symmetric mode (a lone robot has no team).
void useRobotsimsOneRobot(MainWindow& window) {
    ExperimentConfig c = window.controls()->config();
    c.mode = ExperimentMode::Symmetric;
    c.robots = 1;
    window.controls()->setConfig(c);
}

// coopdyna-robotsim with one robot on the paper's arena, writing its calibration to
// `calibration`; the station's options for the hardware rig on its pty and camera, or an empty
// optional (and `error` says why) when robotsim did not come up.
std::optional<GuiOptions> startRobotsim(QProcess& sim, const QString& calibration, QString& error) {
    sim.start(QStringLiteral(COOPDYNA_ROBOTSIM),
              {"--maze", kMaze, "--robots", "1", "--http-port", "0", "--write-calibration",
               calibration, "--exit-with-parent"});
    const auto serial = nextLine(sim, 5000);
    const auto camera = serial ? nextLine(sim, 5000) : std::nullopt;
    if (!serial || !serial->startsWith("serial: ") || !camera || !camera->startsWith("camera: ") ||
        !QTest::qWaitFor([&] { return QFile::exists(calibration); }, 5000)) {
        error = QString::fromUtf8(sim.readAllStandardError());
        return std::nullopt;
    }
    GuiOptions o;
    o.rig = QStringLiteral("hardware");
    o.serial = serial->mid(8);
    o.camera = camera->mid(8);
    o.calibration = calibration;
    return o;
}

// The far side of the hardware path, on its own thread (so that rendering and JPEG encoding do not
// load the UI thread the probe measures): simulated robots behind a pty (rig::PtyRobotSimulator)
// and their camera served as MJPEG over HTTP by a rig::MjpegServer that the test closes and reopens
// on the same port.
class StreamRig {
public:
    explicit StreamRig(const Maze& maze) {
        host_.moveToThread(&thread_);
        thread_.start();
        onThread([this, maze] {
            const std::vector<Cell> homes = robotHomes(maze, 1);
            rig::PtyRobotSimulatorSettings settings;
            sim_ = std::make_unique<rig::PtyRobotSimulator>(maze, homes, sim::RobotPhysics{},
                                                            settings, 5);
            RobotMarkerConfig markers = defaultRobotMarkerConfig();
            markers.robots.resize(1);
            SimulatedCameraOptions options;
            options.width = 640;
            options.height = 480;
            options.seed = 5;
            camera_ = std::make_unique<SimulatedCamera>(maze, markers, options);
            timer_ = std::make_unique<QTimer>();
            timer_->setInterval(66); // 15 frames per second, as a cheap webcam
            QObject::connect(timer_.get(), &QTimer::timeout, [this] {
                std::vector<GroundPose> poses;
                for (int r = 0; r < sim_->arena().robotCount(); ++r)
                    poses.push_back(sim_->arena().robot(r).pose());
                {
                    const std::lock_guard lock(poseMutex_);
                    pose_ = poses.front();
                }
                if (!server_ || server_->clients() == 0) return;
                server_->publish(camera_->render(poses, sim_->arena().time()));
            });
            server_ = std::make_unique<rig::MjpegServer>();
            if (server_->listen(0)) port_ = server_->port();
            timer_->start();
            sim_->start();
        });
    }
    ~StreamRig() {
        onThread([this] {
            timer_.reset();
            server_.reset();
            sim_.reset();
        });
        thread_.quit();
        thread_.wait();
    }
    QString serialPath() { return QString::fromStdString(sim_->serialPath()); }
    QString url() const { return QStringLiteral("http://127.0.0.1:%1/stream.mjpg").arg(port_); }
    quint16 port() const { return port_; }
    // The perfect calibration of the camera (its four outer maze corners), as coopdyna-robotsim
    // writes it.
    bool writeCalibration(const QString& path, const Maze& maze) {
        std::vector<PointPair> pairs;
        for (const Eigen::Vector2d& g : mazeOuterCornersGround(maze))
            pairs.push_back({*camera_->homography().toImage(g), g});
        return saveCalibrationFile(fitCalibration(pairs, {}, 640, 480), path).empty();
    }
    // The stream ends: the server and every client connection close.
    void closeStream() {
        onThread([this] { server_.reset(); });
    }
    bool reopenStream() {
        bool ok = false;
        onThread([this, &ok] {
            server_ = std::make_unique<rig::MjpegServer>();
            ok = server_->listen(port_);
        });
        return ok;
    }
    // The robot's true pose (the simulation's, not the tracker's), as of the last camera tick; read
    // without waiting for the rig's thread, so that the test does not block the UI thread it
    // measures.
    GroundPose truePose() {
        const std::lock_guard lock(poseMutex_);
        return pose_;
    }

private:
    template <typename F> void onThread(F f) {
        QMetaObject::invokeMethod(&host_, f, Qt::BlockingQueuedConnection);
    }

    QThread thread_;
    QObject host_;
    std::unique_ptr<rig::PtyRobotSimulator> sim_;
    std::unique_ptr<SimulatedCamera> camera_;
    std::unique_ptr<rig::MjpegServer> server_;
    std::unique_ptr<QTimer> timer_;
    quint16 port_ = 0;
    std::mutex poseMutex_;
    GroundPose pose_;
};

int visibleDialogs() {
    int n = 0;
    for (QWidget* w : QApplication::topLevelWidgets())
        n += qobject_cast<QDialog*>(w) && w->isVisible() ? 1 : 0;
    return n;
}

} // namespace

class HardwareStationTest : public QObject {
    Q_OBJECT

    QTemporaryDir tmp_;

private slots:
    void initTestCase() {
        QVERIFY(tmp_.isValid());
        coopdyna::testing::useTestSettings();
    }

    void robotsimCameraAndRadioDriveTheStationAndEstopReachesTheRadio() {
        QProcess sim;
        QString error;
        const std::optional<GuiOptions> started =
            startRobotsim(sim, tmp_.filePath(QStringLiteral("cal.json")), error);
        QVERIFY2(started, qPrintable(error));
        {
            GuiOptions o = *started;
            o.recordDir = tmp_.filePath(QStringLiteral("session"));
            o.screenshot = tmp_.filePath(QStringLiteral("unused.png"));
            const MazeLoad maze = loadMazeFile(kMaze);
            QVERIFY(maze.maze);
            MainWindow window(o, *maze.maze, kMaze);
            window.show();
            QVERIFY(QTest::qWaitForWindowExposed(&window));
            QVERIFY(window.calibration().has_value());
            // Real robots run in real time: no time-scale box (issue 27).
            QVERIFY(!window.controls()->rigTimeScaleBox()->isVisibleTo(window.controls()));
            // The MJPEG frames arrive and are drawn in camera mode through the file's calibration.
            QTRY_VERIFY_WITH_TIMEOUT(!window.arenaView()->cameraFrame().isNull(), 10000);
            QVERIFY(window.arenaView()->cameraMode());

            useRobotsimsOneRobot(window);
            window.startOrResume();
            QTRY_COMPARE_WITH_TIMEOUT(rigOf(window).state(), EngineState::Running, 5000);
            // The tracker sees the robot through the camera, and the radio link is up.
            QTRY_VERIFY_WITH_TIMEOUT(window.arenaView()->team() &&
                                         window.arenaView()->team()->rig &&
                                         window.arenaView()->team()->robots.size() == 1 &&
                                         *window.arenaView()->team()->robots[0].tracked &&
                                         *window.arenaView()->team()->robots[0].linkUp,
                                     15000);
            // A few decisions on the robot before the stop, for the recording (below).
            QTRY_VERIFY_WITH_TIMEOUT(window.arenaView()->team()->tick >= 3, 30000);
            // Issue 27: Pause holds the robot where it stands (stop frames), the run waits;
            // Resume continues the same run.
            window.pause();
            QCOMPARE(rigOf(window).state(), EngineState::Paused);
            QTRY_VERIFY_WITH_TIMEOUT(window.arenaView()->team()->robots[0].lastCommand == "stop",
                                     5000);
            const long pausedAt = window.arenaView()->team()->tick;
            QTest::qWait(500);
            QCOMPARE(window.arenaView()->team()->tick, pausedAt);
            QCOMPARE(window.statusFields()->stateText(), QStringLiteral("paused by the operator"));
            window.startOrResume();
            QCOMPARE(rigOf(window).state(), EngineState::Running);
            QTRY_VERIFY_WITH_TIMEOUT(window.arenaView()->team()->tick > pausedAt &&
                                         window.arenaView()->team()->run == 1,
                                     15000);

            // Issue 29 on the hardware rig: an obstacle painted in the virtual maze while the
            // robot drives takes effect at its next decision.
            QSignalSpy applied(&rigOf(window), &RigBackend::mazeChangeApplied);
            window.findChild<QAction*>(QStringLiteral("tool-obstacles"))->trigger();
            const TeamSnapshotPtr now = window.arenaView()->team();
            const RobotSnapshot& robot = now->robots[0];
            const Cell corner = robot.position == Cell{0, 7} || robot.drivingTo == Cell{0, 7}
                                    ? Cell{5, 0}
                                    : Cell{0, 7};
            window.document().beginStroke();
            window.document().paintCell(corner, true);
            window.document().endStroke();
            QVERIFY(window.document().maze().isObstacle(corner));
            QVERIFY(applied.wait(15000));
            QTRY_VERIFY_WITH_TIMEOUT(window.arenaView()->team()->maze.isObstacle(corner), 5000);
            QSignalSpy estop(&rigOf(window), &RigBackend::emergencyStopRequested);
            window.emergencyStop();
            QCOMPARE(estop.count(), 1);
            QCOMPARE(rigOf(window).state(), EngineState::EmergencyStopped);
            QTRY_VERIFY_WITH_TIMEOUT(
                window.arenaView()->team()->state == EngineState::EmergencyStopped &&
                    window.arenaView()->team()->robots[0].lastCommand == "stop",
                5000);
            // The E-STOP latches (issue 27): held, then released, the same run drives on.
            QVERIFY(window.emergencyStopLatched());
            const long heldAt = window.arenaView()->team()->tick;
            window.releaseEmergencyStop(); // a --screenshot run has no operator to ask: yes
            QCOMPARE(rigOf(window).state(), EngineState::Running);
            QTRY_VERIFY_WITH_TIMEOUT(window.arenaView()->team()->tick > heldAt &&
                                         window.arenaView()->team()->run == 1,
                                     15000);
            window.emergencyStop();
            // The recording, written on the recorder's thread in the order it was posted: the
            // run's files, its start checkpoint, and the E-STOP after the start in events.log.
            rigOf(window).flushRecording();
            const QDir session(o.recordDir);
            for (const char* name :
                 {"run-1.maze", "run-1-parameters.json", "run-1-calibration.json", "legs.csv",
                  "checkpoint.txt", "events.log"})
                QVERIFY2(session.exists(QString::fromLatin1(name)), name);
            QFile events(session.filePath(QStringLiteral("events.log")));
            QVERIFY(events.open(QIODevice::ReadOnly));
            const QString log = QString::fromUtf8(events.readAll());
            const qsizetype started = log.indexOf(QStringLiteral("rig: hardware"));
            QVERIFY2(started >= 0, qPrintable(log));
            QVERIFY2(log.indexOf(QStringLiteral("E-STOP"), started) > started, qPrintable(log));
            QVERIFY2(log.indexOf(QStringLiteral("maze-changed decision="), started) > started,
                     qPrintable(log));
            QVERIFY2(log.indexOf(QStringLiteral("resumed cause=estop"), started) > started,
                     qPrintable(log));
            QVERIFY2(log.indexOf(QStringLiteral("paused cause=operator-pause decision="), started) >
                             started &&
                         log.indexOf(QStringLiteral("resumed cause=operator-pause"), started) >
                             started,
                     qPrintable(log));
            // recording.log (issue 30): the decisions made on coopdyna-robotsim's robot re-derived
            // from what was recorded (the rig's thread hands its records over within 0.1 s).
            testing::RecordingCheck check;
            QTRY_VERIFY_WITH_TIMEOUT((rigOf(window).flushRecording(),
                                      check = testing::verifySession(o.recordDir),
                                      check.problem.isEmpty() && check.decisions >= 3),
                                     5000);
            QCOMPARE(check.runs, 1);
        }
        sim.terminate();
        if (!sim.waitForFinished(3000)) sim.kill();
        sim.waitForFinished(3000);
    }

    // Issue 27, the truth before, during and after a run on the hardware rig: before Start (the
    // maze, the calibration and the robots known) the robot is tracked through the camera and its
    // link is up: the arena has its tracked disc in its home cell, the robots table says tracked
    // and up, and nothing drives. Start takes over the same link (the port is not opened again);
    // after Stop the table shows the robot tracked, linked and at stop, and the rig still tracks.
    void theRobotsAreTrackedAndLinkedBeforeStartAndShownStoppedAfterTheRun() {
        QProcess sim;
        QString error;
        const std::optional<GuiOptions> started =
            startRobotsim(sim, tmp_.filePath(QStringLiteral("before-cal.json")), error);
        QVERIFY2(started, qPrintable(error));
        {
            GuiOptions o = *started;
            o.screenshot = tmp_.filePath(QStringLiteral("unused.png"));
            const MazeLoad maze = loadMazeFile(kMaze);
            QVERIFY(maze.maze);
            MainWindow window(o, *maze.maze, kMaze);
            window.show();
            QVERIFY(QTest::qWaitForWindowExposed(&window));
            useRobotsimsOneRobot(window);
            const auto team = [&window] { return window.arenaView()->team(); };
            const auto cell = [&window](int column) {
                return window.robotsModel()->index(0, column).data().toString();
            };
            QTRY_VERIFY_WITH_TIMEOUT(team() && team()->rig && team()->robots.size() == 1 &&
                                         team()->robots[0].tracked && *team()->robots[0].tracked &&
                                         team()->robots[0].groundPose && team()->robots[0].linkUp &&
                                         *team()->robots[0].linkUp,
                                     15000);
            QCOMPARE(rigOf(window).state(), EngineState::Idle);
            QCOMPARE(team()->state, EngineState::Idle);
            // The tracked disc stands in the robot's home cell (robotsim puts it there).
            const RobotSnapshot& before = team()->robots[0];
            QCOMPARE(
                cellAtGround(before.groundPose->x, before.groundPose->y, maze.maze->cellSide()),
                robotHomes(*maze.maze, 1).front());
            QCOMPARE(before.position, robotHomes(*maze.maze, 1).front());
            QCOMPARE(before.lastCommand, std::string("stop"));
            QTRY_COMPARE_WITH_TIMEOUT(cell(RobotsTableModel::Tracking), QStringLiteral("tracked"),
                                      5000);
            QCOMPARE(cell(RobotsTableModel::Link), QStringLiteral("up"));
            QCOMPARE(cell(RobotsTableModel::Position),
                     QStringLiteral("(%1, %2)").arg(before.position.row).arg(before.position.col));
            rig::HardwareRig* hardware = rigOf(window).hardwareRig();
            QVERIFY(hardware && hardware->link() && hardware->linkUp());
            QVERIFY(!hardware->trialRunning());
            radio::RadioLink* const link = hardware->link();
            QSignalSpy reconnected(hardware, &rig::HardwareRig::radioConnected);

            // The run: on the same link.
            window.startOrResume();
            QTRY_COMPARE_WITH_TIMEOUT(rigOf(window).state(), EngineState::Running, 5000);
            QCOMPARE(hardware->link(), link);
            // It drives: the stop after it is a change the table must show.
            QTRY_VERIFY_WITH_TIMEOUT(team()->state == EngineState::Running && team()->tick >= 1 &&
                                         team()->robots[0].lastCommand != "stop",
                                     30000);

            // After the run: stopped, still tracked and linked.
            window.stop();
            QTRY_COMPARE_WITH_TIMEOUT(rigOf(window).state(), EngineState::Stopped, 15000);
            QTRY_VERIFY_WITH_TIMEOUT(team()->state == EngineState::Stopped, 5000);
            QCOMPARE(cell(RobotsTableModel::Command), QStringLiteral("stop"));
            QCOMPARE(cell(RobotsTableModel::Tracking), QStringLiteral("tracked"));
            QCOMPARE(cell(RobotsTableModel::Link), QStringLiteral("up"));
            QCOMPARE(hardware->link(), link);
            QVERIFY(hardware->linkUp());
            const long tracked = hardware->framesTracked();
            QTRY_VERIFY_WITH_TIMEOUT(hardware->framesTracked() > tracked + 5, 5000);
            QCOMPARE(reconnected.count(), 0); // the serial port was opened once
        }
        sim.terminate();
        if (!sim.waitForFinished(3000)) sim.kill();
        sim.waitForFinished(3000);
    }

    // The UI thread is blocked for a second mid-trial on coopdyna-robotsim (as a long repaint or a
    // stalled dialog would): the capture hands its frames to the tracker on the rig's own threads,
    // so the trial does not pause, the radio keeps writing a frame per airtime, the tracker keeps
    // its rate, and commands computed from the frames captured meanwhile reach the wire.
    void blockingTheUiThreadForASecondPausesNeitherTheTrialNorTheRadioNorTheTracker() {
#ifdef COOPDYNA_SANITIZER_BUILD
        // A measurement of real-time rates (tracking, radio frames) of a sanitizer-built station
        // against a sanitizer-built robotsim, both several times slower: what it would measure is
        // the sanitizer (docs/reliability.md, "Sanitizers"). The default build runs it in CI.
        QSKIP("real-time rates in a sanitizer build (docs/reliability.md, Sanitizers)");
#endif
        QProcess sim;
        QString error;
        const std::optional<GuiOptions> started =
            startRobotsim(sim, tmp_.filePath(QStringLiteral("stall-cal.json")), error);
        QVERIFY2(started, qPrintable(error));
        {
            GuiOptions o = *started;
            o.screenshot = tmp_.filePath(QStringLiteral("unused.png"));
            const MazeLoad maze = loadMazeFile(kMaze);
            QVERIFY(maze.maze);
            MainWindow window(o, *maze.maze, kMaze);
            window.show();
            QVERIFY(QTest::qWaitForWindowExposed(&window));
            useRobotsimsOneRobot(window);
            window.startOrResume();
            QTRY_COMPARE_WITH_TIMEOUT(rigOf(window).state(), EngineState::Running, 5000);
            const auto team = [&window] { return window.arenaView()->team(); };
            QTRY_VERIFY_WITH_TIMEOUT(team() && team()->rig && team()->robots.size() == 1 &&
                                         *team()->robots[0].tracked && *team()->robots[0].linkUp &&
                                         team()->faults.empty() &&
                                         team()->robots[0].lastCommand != "stop",
                                     15000);
            rig::HardwareRig* hardware = rigOf(window).hardwareRig();
            QVERIFY(hardware && hardware->link());
            QSignalSpy pauses(hardware, &rig::HardwareRig::pauseChanged);

            // A second of normal running: the rates to keep.
            QElapsedTimer clock;
            clock.start();
            const long frames0 = hardware->framesTracked();
            const long long bytes0 = hardware->link()->bytesWritten();
            coopdyna::testing::waitMs(1000);
            const double freeS = clock.restart() / 1000.0;
            const long frames1 = hardware->framesTracked();
            const long long bytes1 = hardware->link()->bytesWritten();
            hardware->takeLatencySamples();
            // The UI thread does nothing for a second.
            QThread::msleep(1000);
            const double blockedS = clock.elapsed() / 1000.0;
            const long frames2 = hardware->framesTracked();
            const long long bytes2 = hardware->link()->bytesWritten();
            std::vector<double> latency = hardware->takeLatencySamples();
            // Whatever the rig's threads queued for this thread meanwhile arrives now.
            QCoreApplication::sendPostedEvents();
            QCoreApplication::processEvents();

            const double trackedFree = (frames1 - frames0) / freeS;
            const double trackedBlocked = (frames2 - frames1) / blockedS;
            const double radioFrame = radio::airtime(radio::frameSize(1), 1200);
            const double framesBlocked =
                static_cast<double>(bytes2 - bytes1) / radio::frameSize(1) / blockedS;
            const double framesFree =
                static_cast<double>(bytes1 - bytes0) / radio::frameSize(1) / freeS;
            std::sort(latency.begin(), latency.end());
            const double median = latency.empty() ? -1 : latency[latency.size() / 2];
            qInfo(
                "UI blocked %.2f s: tracked %.1f fps (free %.1f), radio %.1f frames/s (free %.1f, "
                "airtime allows %.1f), %zu commands from frames captured meanwhile reached the "
                "wire, median %.1f ms after capture",
                blockedS, trackedBlocked, trackedFree, framesBlocked, framesFree, 1 / radioFrame,
                latency.size(), median);
            QCOMPARE(pauses.count(), 0); // no cause paused the trial, before, during or after
            QVERIFY(team()->faults.empty());
            QCOMPARE(rigOf(window).state(), EngineState::Running);
            QVERIFY2(trackedFree > 5, "the camera delivers frames");
            QVERIFY2(trackedBlocked >= 0.8 * trackedFree, "tracking kept its rate");
            // A frame per airtime, as in the free second (the windows' edges cut a frame or two
            // either way; a UI-bound link would lose the whole second).
            QVERIFY2(framesBlocked * blockedS >= framesFree * freeS - 3 &&
                         framesBlocked >= 0.85 / radioFrame,
                     "the radio kept its frame rate");
            QVERIFY2(latency.size() >= 5, "commands from new frames reached the wire");
            window.stop();
        }
        sim.terminate();
        if (!sim.waitForFinished(3000)) sim.kill();
        sim.waitForFinished(3000);
    }

    // Start errors appear in the window, not only on the console: a serial port that cannot be
    // opened and a camera that cannot be reached are both named in the banner, at the same time,
    // before Start (issue 27) and after it.
    void startErrorsOfTheSerialPortAndTheCameraAreShownInTheWindow() {
        const QString calibration = tmp_.filePath(QStringLiteral("start-cal.json"));
        QProcess sim; // only for its calibration file
        sim.start(QStringLiteral(COOPDYNA_ROBOTSIM),
                  {"--maze", kMaze, "--http-port", "0", "--write-calibration", calibration,
                   "--exit-with-parent"});
        QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(calibration), 5000);
        sim.terminate();
        sim.waitForFinished(3000);
        GuiOptions o;
        o.rig = QStringLiteral("hardware");
        o.serial = tmp_.filePath(QStringLiteral("no-such-tty"));
        o.camera = QStringLiteral("http://127.0.0.1:9/none.mjpg"); // the discard port: refused
        o.calibration = calibration;
        o.recordDir = tmp_.filePath(QStringLiteral("start-session"));
        o.screenshot = tmp_.filePath(QStringLiteral("unused.png"));
        const MazeLoad maze = loadMazeFile(kMaze);
        QVERIFY(maze.maze);
        MainWindow window(o, *maze.maze, kMaze);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QTRY_VERIFY_WITH_TIMEOUT(window.banner()->text().contains(QStringLiteral("Camera gone")),
                                 15000);
        QVERIFY(window.banner()->text().contains(QStringLiteral("127.0.0.1:9")));
        // Issue 27: before Start the link is opened for the robots shown, so a port that cannot be
        // opened is named too, and the robots table says the link is down and nothing is tracked.
        QTRY_VERIFY_WITH_TIMEOUT(window.banner()->text().contains(QStringLiteral("no-such-tty")),
                                 10000);
        QTRY_VERIFY_WITH_TIMEOUT(
            window.robotsModel()->rowCount() > 0 &&
                window.robotsModel()->index(0, RobotsTableModel::Link).data().toString() ==
                    QStringLiteral("DOWN") &&
                window.robotsModel()->index(0, RobotsTableModel::Tracking).data().toString() ==
                    QStringLiteral("LOST"),
            10000);
        QCOMPARE(rigOf(window).state(), EngineState::Idle);
        window.startOrResume();
        QTRY_VERIFY_WITH_TIMEOUT(window.banner()->text().contains(QStringLiteral("no-such-tty")),
                                 10000);
        QVERIFY2(window.banner()->text().contains(QStringLiteral("Camera gone")),
                 qPrintable(window.banner()->text()));
        QVERIFY(window.banner()->isVisible());
        window.stop();
    }

    // A real camera stream ends mid-trial: the MJPEG server closes (cv::VideoCapture reading it
    // over HTTP gets end of stream). The operator sees it once in the banner and no dialog; the
    // robot is stopped and the trial pauses (tracking lost); the UI thread is never blocked 50 ms.
    // When the stream is back, the capture reconnects (its backoff), the banner clears and the
    // trial resumes.
    void aRealStreamEndingMidTrialStopsTheRobotsOnceAndRecovers() {
        const MazeLoad maze = loadMazeFile(kMaze);
        QVERIFY(maze.maze);
        StreamRig rig(*maze.maze);
        QVERIFY(rig.port() != 0);
        const QString calibration = tmp_.filePath(QStringLiteral("stream-cal.json"));
        QVERIFY(rig.writeCalibration(calibration, *maze.maze));
        GuiOptions o;
        o.rig = QStringLiteral("hardware");
        o.serial = rig.serialPath();
        o.camera = rig.url();
        o.calibration = calibration;
        o.recordDir = tmp_.filePath(QStringLiteral("stream-session"));
        o.screenshot = tmp_.filePath(QStringLiteral("unused.png"));
        MainWindow window(o, *maze.maze, kMaze);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QTRY_VERIFY_WITH_TIMEOUT(!window.arenaView()->cameraFrame().isNull(), 10000);
        useRobotsimsOneRobot(window);
        window.startOrResume();
        QTRY_COMPARE_WITH_TIMEOUT(rigOf(window).state(), EngineState::Running, 5000);
        const auto team = [&window] { return window.arenaView()->team(); };
        QTRY_VERIFY_WITH_TIMEOUT(team() && team()->rig && team()->robots.size() == 1 &&
                                     *team()->robots[0].tracked && *team()->robots[0].linkUp &&
                                     team()->robots[0].lastCommand != "stop",
                                 15000);
        const int reportsBefore = window.banner()->reportCount();

        // 1. The stream ends. (The probe starts after the call, which waits for the rig's thread.)
        rig.closeStream();
        coopdyna::testing::EventLoopProbe probe;
        QTRY_VERIFY_WITH_TIMEOUT(window.banner()->text().contains(QStringLiteral("Camera gone")),
                                 8000);
        QTRY_VERIFY_WITH_TIMEOUT(
            team()->holds(RunCause::CameraGone) && team()->robots[0].lastCommand == "stop", 5000);
        QTRY_COMPARE_WITH_TIMEOUT(*team()->robots[0].posesPerSecond, 0.0,
                                  3000); // no frames, no poses
        QCOMPARE(rigOf(window).state(),
                 EngineState::Running); // paused by the supervisor, not stopped
        // The robot has come to rest: it no longer moves on the floor.
        coopdyna::testing::waitMs(1000);
        const GroundPose a = rig.truePose();
        coopdyna::testing::waitMs(400);
        const GroundPose b = rig.truePose();
        QVERIFY2(std::hypot(a.x - b.x, a.y - b.y) < 0.002,
                 qPrintable(QString::number(std::hypot(a.x - b.x, a.y - b.y))));
        // The capture retries (250 ms, 500 ms, 1 s, ...) while the stream is away: still one
        // notice.
        coopdyna::testing::waitMs(2000);
        QCOMPARE(window.banner()->reportCount(), reportsBefore + 1);
        QVERIFY(window.banner()->isVisible() &&
                window.banner()->text().contains(QStringLiteral("Camera gone")));
        QCOMPARE(visibleDialogs(), 0);
        const double outage = probe.maxHeldMs();
        const std::string outageWhy = probe.summary();

        // 2. The stream is back on the same URL.
        QVERIFY(rig.reopenStream());
        probe.reset();
        QTRY_VERIFY_WITH_TIMEOUT(team()->faults.empty() && *team()->robots[0].tracked, 15000);
        QTRY_VERIFY_WITH_TIMEOUT(!window.banner()->isVisible(), 5000); // the cause is resolved
        QTRY_VERIFY_WITH_TIMEOUT(team()->robots[0].lastCommand != "stop", 10000);
        QTRY_VERIFY_WITH_TIMEOUT(*team()->robots[0].posesPerSecond > 3, 5000); // 15 fps camera
        const double recovery = probe.maxHeldMs();
        const std::string recoveryWhy = probe.summary();
        QCOMPARE(window.banner()->reportCount(), reportsBefore + 1);
        QCOMPARE(visibleDialogs(), 0);
        qInfo("UI event loop, longest held: stream gone %.1f ms, stream back %.1f ms", outage,
              recovery);
        QVERIFY2(outage < coopdyna::testing::kUiHeldLimitMs, outageWhy.c_str());
        QVERIFY2(recovery < coopdyna::testing::kUiHeldLimitMs, recoveryWhy.c_str());
        window.stop();
    }
};

QTEST_MAIN(HardwareStationTest)
#include "HardwareStationTest.moc"
