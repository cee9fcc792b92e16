// The operator station on the hardware path with no hardware: coopdyna-robotsim's pty (the serial
// radio) and MJPEG camera, its calibration file; frames, tracked robots and E-STOP to the radio.
#include "ArenaView.h"
#include "MainWindow.h"
#include "NoticeBanner.h"
#include "TrialControlsPanel.h"
#include "files/MazeFile.h"

#include <QProcess>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>

#include <algorithm>
#include <optional>

using namespace coopdyna;

namespace {

const QString kMaze = QStringLiteral(COOPDYNA_MAZE_DIR "/paper-two-robots.maze");

std::optional<QString> nextLine(QProcess& p, int ms) {
    if (!QTest::qWaitFor([&] { return p.canReadLine() || p.waitForReadyRead(10); }, ms)) return std::nullopt;
    return QString::fromUtf8(p.readLine()).trimmed();
}

} // namespace

class HardwareStationTest : public QObject {
    Q_OBJECT

    QTemporaryDir tmp_;

private slots:
    void initTestCase() {
        QVERIFY(tmp_.isValid());
        QStandardPaths::setTestModeEnabled(true);
        QCoreApplication::setOrganizationName(QStringLiteral("coopdyna-tests"));
        QCoreApplication::setApplicationName(QStringLiteral("coopdyna-tests"));
        QSettings().clear();
    }

    void robotsimCameraAndRadioDriveTheStationAndEstopReachesTheRadio() {
        const QString calibration = tmp_.filePath(QStringLiteral("cal.json"));
        QProcess sim;
        sim.start(QStringLiteral(COOPDYNA_ROBOTSIM),
                  {"--maze", kMaze, "--robots", "1", "--http-port", "0", "--write-calibration", calibration});
        const auto serial = nextLine(sim, 5000);
        QVERIFY2(serial && serial->startsWith("serial: "), qPrintable(sim.readAllStandardError()));
        const auto camera = nextLine(sim, 5000);
        QVERIFY2(camera && camera->startsWith("camera: "), qPrintable(sim.readAllStandardError()));
        QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(calibration), 5000);

        {
            GuiOptions o;
            o.rig = QStringLiteral("hardware");
            o.serial = serial->mid(8);
            o.camera = camera->mid(8);
            o.calibration = calibration;
            o.recordDir = tmp_.filePath(QStringLiteral("session"));
            o.screenshot = tmp_.filePath(QStringLiteral("unused.png"));
            const MazeLoad maze = loadMazeFile(kMaze);
            QVERIFY(maze.maze);
            MainWindow window(o, *maze.maze, kMaze);
            window.show();
            QVERIFY(QTest::qWaitForWindowExposed(&window));
            QVERIFY(window.calibration().has_value());
            // The MJPEG frames arrive and are drawn in camera mode through the file's calibration.
            QTRY_VERIFY_WITH_TIMEOUT(!window.arenaView()->cameraFrame().isNull(), 10000);
            QVERIFY(window.arenaView()->cameraMode());

            ExperimentConfig c = window.controls()->config();
            c.mode = ExperimentMode::Symmetric;
            c.robots = 1;
            window.controls()->setConfig(c);
            window.startOrResume();
            QTRY_COMPARE_WITH_TIMEOUT(window.rig().state(), EngineState::Running, 5000);
            // The tracker sees the robot through the camera, and the radio link is up.
            QTRY_VERIFY_WITH_TIMEOUT(window.arenaView()->team() && window.arenaView()->team()->rig &&
                                         window.arenaView()->team()->robots.size() == 1 &&
                                         *window.arenaView()->team()->robots[0].tracked &&
                                         *window.arenaView()->team()->robots[0].linkUp,
                                     15000);
            QSignalSpy estop(&window.rig(), &RigEngine::emergencyStopRequested);
            window.emergencyStop();
            QCOMPARE(estop.count(), 1);
            QCOMPARE(window.rig().state(), EngineState::EmergencyStopped);
            QTRY_VERIFY_WITH_TIMEOUT(window.arenaView()->team()->state == EngineState::EmergencyStopped &&
                                         window.arenaView()->team()->robots[0].lastCommand == "stop",
                                     5000);
        }
        sim.terminate();
        if (!sim.waitForFinished(3000)) sim.kill();
        sim.waitForFinished(3000);
    }
};

QTEST_MAIN(HardwareStationTest)
#include "HardwareStationTest.moc"
