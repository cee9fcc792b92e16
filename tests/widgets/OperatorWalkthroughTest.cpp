// The operator's walkthrough on the hardware path with no hardware, as a new user would try it:
// coopdyna-robotsim as the rig (its pty as the radio, reached through a stable link, and its MJPEG
// camera), a trial, robotsim killed mid-trial (the state label and the banner must say camera gone
// and radio lost, the rates none), robotsim restarted (the placement step: no robot drives until
// each stands where its agent believes), E-STOP by F12 with a menu open (Esc there only closes
// it) and its release, then *Go on from where they are* and the trial finishing from there (with
// the default planner, prioritized sweeping, about 90 s of robotsim at time scale 2). Run offscreen
// by ctest (widgets.OperatorWalkthroughTest) and on a real X server by CI's walkthrough stage
// (scripts/walkthrough.sh: xvfb-run, the xcb platform), which saves the screenshots into
// $COOPDYNA_SHOTS_DIR (docs/images when refreshing them).
#include "ArenaView.h"
#include "EmergencyStopKey.h"
#include "MainWindow.h"
#include "NoticeBanner.h"
#include "StatusFields.h"
#include "TrialControlsPanel.h"
#include "WindowBackends.h"
#include "files/MazeFile.h"
#include "support/TestSettings.h"

#include <QDir>
#include <QGuiApplication>
#include <QMenu>
#include <QMenuBar>
#include <QPixmap>
#include <QProcess>
#include <QPushButton>
#include <QScreen>
#include <QSet>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QUrl>
#include <optional>

using namespace coopdyna;

namespace {

const QString kMaze = QStringLiteral(COOPDYNA_MAZE_DIR "/paper-two-robots.maze");

// coopdyna-robotsim with its camera on `port` (0: any) and its pty behind `link`.
class RobotSim {
public:
    bool start(const QString& link, quint16 port, const QString& calibration) {
        process_ = std::make_unique<QProcess>();
        process_->start(QStringLiteral(COOPDYNA_ROBOTSIM),
                        {"--time-scale", "2", "--http-port", QString::number(port), "--serial-link",
                         link, "--write-calibration", calibration, "--exit-with-parent"});
        serial_.clear();
        url_.clear();
        return QTest::qWaitFor(
                   [&] {
                       while (process_->canReadLine()) {
                           const QString line = QString::fromUtf8(process_->readLine()).trimmed();
                           if (line.startsWith("serial: ")) serial_ = line.mid(8);
                           if (line.startsWith("camera: ")) url_ = line.mid(8);
                       }
                       if (process_->state() == QProcess::NotRunning) return true;
                       if (serial_.isEmpty() || url_.isEmpty()) process_->waitForReadyRead(20);
                       return !serial_.isEmpty() && !url_.isEmpty();
                   },
                   8000) &&
               !url_.isEmpty();
    }
    void kill() {
        if (!process_) return;
        process_->kill(); // SIGKILL: no goodbye on the pty, the HTTP connection just drops
        process_->waitForFinished(3000);
        process_.reset();
    }
    ~RobotSim() {
        if (process_) {
            process_->terminate();
            if (!process_->waitForFinished(3000)) process_->kill();
            process_->waitForFinished(3000);
        }
    }
    QString url() const { return url_; }
    quint16 port() const { return static_cast<quint16>(QUrl(url_).port()); }
    QString error() const {
        return process_ ? QString::fromUtf8(process_->readAllStandardError()) : QString();
    }

private:
    std::unique_ptr<QProcess> process_;
    QString serial_, url_;
};

} // namespace

class OperatorWalkthroughTest : public QObject {
    Q_OBJECT

    QTemporaryDir tmp_;
    QString shots_;

    // What the operator sees: on X11 grabbed from the display, offscreen rendered by the widgets.
    void shoot(QWidget& window, const QString& name) {
        QCoreApplication::processEvents();
        QPixmap shot;
        if (QGuiApplication::platformName() == QLatin1String("xcb") && window.screen())
            shot = window.screen()->grabWindow(window.winId());
        if (shot.isNull()) shot = window.grab();
        const QString path = QDir(shots_).filePath(name);
        QVERIFY2(shot.save(path, "PNG"), qPrintable(path));
        qInfo("walkthrough: %s (%dx%d, %s)", qPrintable(path), shot.width(), shot.height(),
              qPrintable(QGuiApplication::platformName()));
    }

private slots:
    void initTestCase() {
        QVERIFY(tmp_.isValid());
        coopdyna::testing::useTestSettings();
        shots_ = qEnvironmentVariable("COOPDYNA_SHOTS_DIR");
        if (shots_.isEmpty()) shots_ = tmp_.filePath(QStringLiteral("shots"));
        QVERIFY(QDir().mkpath(shots_));
    }

    void killRobotsimMidTrialRestartItPlaceTheRobotsEstopWithAMenuOpen() {
        const QString link = tmp_.filePath(QStringLiteral("robotsim-tty"));
        const QString calibration = tmp_.filePath(QStringLiteral("cal.json"));
        RobotSim sim;
        QVERIFY2(sim.start(link, 0, calibration), qPrintable(sim.error()));

        GuiOptions o;
        o.rig = QStringLiteral("hardware");
        o.serial = link;
        o.camera = sim.url();
        o.calibration = calibration;
        o.recordDir = tmp_.filePath(QStringLiteral("session"));
        o.screenshot = tmp_.filePath(QStringLiteral("unused.png")); // no settings, no dialogs
        const MazeLoad maze = loadMazeFile(kMaze);
        QVERIFY(maze.maze);
        MainWindow window(o, *maze.maze, kMaze);
        window.resize(1440, 900);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        StatusFields* status = window.statusFields();
        const auto team = [&window] { return window.arenaView()->team(); };
        QTRY_VERIFY_WITH_TIMEOUT(!window.arenaView()->cameraFrame().isNull(), 10000);
        QCOMPARE(window.controls()->config().robots, 2);

        // 1. A trial on robotsim: both robots tracked, the link up, the robots drive.
        window.startOrResume();
        QTRY_COMPARE_WITH_TIMEOUT(rigOf(window).state(), EngineState::Running, 5000);
        QTRY_VERIFY_WITH_TIMEOUT(team() && team()->rig && team()->robots.size() == 2 &&
                                     *team()->robots[0].tracked && *team()->robots[1].tracked &&
                                     *team()->robots[0].linkUp,
                                 15000);
        QTRY_VERIFY_WITH_TIMEOUT(status->stateText() == QStringLiteral("running"), 5000);
        // Until a robot's agent has left its home (so that a restarted robotsim, which puts the
        // robots at their homes, has it out of place).
        const auto away = [&] {
            const TeamSnapshotPtr t = team();
            if (!t) return false;
            for (const RobotSnapshot& r : t->robots)
                if (!(r.position == r.home)) return true;
            return false;
        };
        QTRY_VERIFY_WITH_TIMEOUT(away() && status->cameraText().endsWith(QStringLiteral(" fps")) &&
                                     status->controlText().endsWith(QStringLiteral(" Hz")),
                                 30000);
        shoot(window, QStringLiteral("walkthrough-1-running.png"));

        // 2. robotsim is killed: the camera and the radio are gone together.
        const quint16 port = sim.port();
        sim.kill();
        QTRY_VERIFY_WITH_TIMEOUT(
            status->stateText().contains(QStringLiteral("camera gone")) &&
                status->stateText().contains(QStringLiteral("radio link lost")),
            10000);
        QVERIFY2(status->stateText().startsWith(QStringLiteral("paused: ")),
                 qPrintable(status->stateText()));
        QTRY_VERIFY_WITH_TIMEOUT(
            window.banner()->text().contains(QStringLiteral("Camera gone")) &&
                window.banner()->text().contains(QStringLiteral("Radio link lost")),
            10000);
        QVERIFY(window.banner()->isVisible());
        QTRY_VERIFY_WITH_TIMEOUT(status->cameraText() == QStringLiteral("camera —") &&
                                     status->controlText() == QStringLiteral("control —"),
                                 5000);
        QVERIFY(away()); // the agents still believe where they were
        QCOMPARE(rigOf(window).state(), EngineState::Running); // paused by the rig, not stopped
        shoot(window, QStringLiteral("walkthrough-2-robotsim-killed.png"));

        // 3. robotsim is back (same link, same port), the robots at their homes: before anything
        //    drives, the operator is asked to put each robot back where its agent believes.
        QVERIFY2(sim.start(link, port, calibration), qPrintable(sim.error()));
        QTRY_VERIFY_WITH_TIMEOUT(window.banner()->text().contains(QStringLiteral("place it in")),
                                 40000);
        QVERIFY2(window.banner()->text().contains(QStringLiteral("Before the trial goes on")),
                 qPrintable(window.banner()->text()));
        QTRY_VERIFY_WITH_TIMEOUT(
            !window.banner()->text().contains(QStringLiteral("Camera gone")) &&
                !window.banner()->text().contains(QStringLiteral("Radio link lost")),
            15000);
        QTRY_VERIFY_WITH_TIMEOUT(status->stateText() == QStringLiteral("paused: place the robots"),
                                 5000);
        for (const RobotSnapshot& r : team()->robots)
            QCOMPARE(r.lastCommand, std::string("stop"));
        shoot(window, QStringLiteral("walkthrough-3-placement.png"));

        // 4. Esc while the Run menu is open only closes the menu; F12 (the dedicated key) with the
        // menu open is E-STOP.
        window.activateWindow();
        QMenu* run = nullptr;
        for (QAction* a : window.menuBar()->actions())
            if (a->text().remove('&') == QStringLiteral("Run")) run = a->menu();
        QVERIFY(run);
        run->popup(window.mapToGlobal(QPoint(60, 30)));
        QTRY_VERIFY(run->isVisible());
        QTest::keyClick(run, Qt::Key_Escape);
        QTRY_VERIFY(!run->isVisible());
        QCOMPARE(window.emergencyStopKey()->count(), 0);
        QCOMPARE(rigOf(window).state(), EngineState::Running);
        run->popup(window.mapToGlobal(QPoint(60, 30)));
        QTRY_VERIFY(run->isVisible());
        shoot(window, QStringLiteral("walkthrough-4-menu-open.png"));
        QTest::keyClick(run, Qt::Key_F12);
        QCOMPARE(window.emergencyStopKey()->count(), 1);
        QTRY_COMPARE_WITH_TIMEOUT(rigOf(window).state(), EngineState::EmergencyStopped, 5000);
        run->close();
        QTRY_VERIFY(!run->isVisible());
        QVERIFY(status->stateText().startsWith(QStringLiteral("E-STOP")));
        QTRY_VERIFY_WITH_TIMEOUT(team()->robots[0].lastCommand == "stop" &&
                                     team()->robots[1].lastCommand == "stop",
                                 5000);
        shoot(window, QStringLiteral("walkthrough-5-estop.png"));

        // 6. The E-STOP latches (issue 27): Start is refused naming the release; the Release
        // button (asked first) continues the same run, which the placement still holds: the
        // release never drives a robot that a fault holds (HardwareStationTest shows the robots
        // driving again after a release).
        QVERIFY(window.emergencyStopLatched());
        QVERIFY(window.controls()->releaseButton()->isVisible());
        const long heldAt = team()->tick;
        QVERIFY(!window.controls()->startButton()->isEnabled());
        window.startOrResume(); // F5
        QVERIFY(window.banner()->text().contains(QStringLiteral("release it")));
        QCOMPARE(rigOf(window).state(), EngineState::EmergencyStopped);
        QStringList asked;
        window.setConfirm([&](const QString& title, const QString&) {
            asked << title;
            return true;
        });
        QTest::mouseClick(window.controls()->releaseButton(), Qt::LeftButton);
        QCOMPARE(asked, QStringList{QStringLiteral("Release the E-STOP")});
        QTRY_COMPARE_WITH_TIMEOUT(rigOf(window).state(), EngineState::Running, 5000);
        QTRY_VERIFY_WITH_TIMEOUT(status->stateText() == QStringLiteral("paused: place the robots"),
                                 5000);
        QCOMPARE(team()->run, 1);
        QCOMPARE(team()->tick, heldAt);
        shoot(window, QStringLiteral("walkthrough-6-estop-released.png"));

        // 7. Recovery in place (issue 27): instead of carrying the robots back, the operator
        // accepts where the camera sees them; each agent goes on from there and the run drives on.
        QTRY_VERIFY(window.controls()->acceptTrackedButton()->isVisible());
        QSignalSpy legs(&rigOf(window), &RunBackend::legEnded);
        QTest::mouseClick(window.controls()->acceptTrackedButton(), Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(!team()->holds(RunCause::Placement), 5000);
        QTRY_VERIFY_WITH_TIMEOUT(team()->tick > heldAt, 20000);
        QCOMPARE(team()->run, 1);
        QTRY_VERIFY(!window.controls()->acceptTrackedButton()->isVisible());
        shoot(window, QStringLiteral("walkthrough-7-going-on-from-where-they-are.png"));
        // 8. ... and the trial finishes: both robots end trial 1's back leg at home (issue 27's
        // "accept tracked positions, finishes the trial"). About 90 s at robotsim's time scale 2.
        const auto backLegsOfTrial1 = [&] {
            QSet<int> robots;
            for (const QList<QVariant>& args : legs) {
                const auto leg = args.at(0).value<LegRecord>();
                if (leg.run == 1 && leg.trial == 1 && leg.leg == Leg::Back)
                    robots.insert(leg.robot);
            }
            return robots.size();
        };
        QTRY_VERIFY_WITH_TIMEOUT(backLegsOfTrial1() == 2, 360000);
        QCOMPARE(team()->run, 1);
        for (const RobotSnapshot& r : team()->robots) {
            QVERIFY2(r.trial >= 2 || r.finished, qPrintable(QString::number(r.id)));
        }
        shoot(window, QStringLiteral("walkthrough-8-trial-finished.png"));
    }
};

QTEST_MAIN(OperatorWalkthroughTest)
#include "OperatorWalkthroughTest.moc"
