// The operator's walkthrough on the hardware path with no hardware, as a new user would try it:
// coopdyna-robotsim as the rig (its pty as the radio, reached through a stable link, and its MJPEG
// camera), a trial, robotsim killed mid-trial (the state label and the banner must say camera gone
// and radio lost, the rates none), robotsim restarted (the placement step: no robot drives until
// each stands where its agent believes), E-STOP by F12 with a menu open (Esc there only closes
// it) and its release, then *Go on from where they are* and the trial finishing from there (with
// the default planner, prioritized sweeping, about 90 s of robotsim at time scale 2). Before the
// kill, Pause and Resume by their buttons; at the end, Stop and the session resumed at the
// decision it stopped at (issue 27). Run offscreen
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
#include "files/SessionEventLog.h"
#include "support/FileBytes.h"
#include "support/TestSettings.h"

#include <QDir>
#include <QGuiApplication>
#include <QMenu>
#include <QMenuBar>
#include <QPixmap>
#include <QProcess>
#include <QPushButton>
#include <QRegularExpression>
#include <QScreen>
#include <QSet>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <QUrl>
#include <algorithm>
#include <optional>

using namespace coopdyna;
using coopdyna::testing::fileBytes;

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

// A button of the trial controls by its text (Pause and Stop have no accessor of their own).
QPushButton* controlButton(MainWindow& window, const QString& text) {
    for (QPushButton* b : window.controls()->findChildren<QPushButton*>())
        if (b->text() == text) return b;
    return nullptr;
}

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
        const QString events = QDir(o.recordDir).filePath(QStringLiteral("events.log"));
        // The decision of events.log's last `type` line with `cause` ("paused cause=operator-pause
        // decision=N"), -1 for none.
        const auto loggedDecision = [&](SessionEventType type, RunCause cause) {
            rigOf(window).flushRecording();
            long decision = -1;
            for (const SessionEventLine& l : loadSessionEvents(events))
                if (l.event.type == type && l.event.cause == cause)
                    decision = l.event.field(QStringLiteral("decision")).toLong();
            return decision;
        };
        const auto allStopped = [&] {
            for (const RobotSnapshot& r : team()->robots)
                if (r.lastCommand != "stop") return false;
            return true;
        };

        // 1b. Pause on the hardware rig pauses (issue 27): every robot gets stop where it stands,
        // no decision is made while paused; Resume (the Start button) continues the same run. The
        // pause reaches the rig's thread queued, so a decision made meanwhile may still come: the
        // decision it paused at is the one events.log names, from the rig's thread.
        QPushButton* const pauseButton = controlButton(window, QStringLiteral("Pause"));
        QVERIFY(pauseButton && pauseButton->isEnabled());
        QTest::mouseClick(pauseButton, Qt::LeftButton);
        QTRY_COMPARE_WITH_TIMEOUT(rigOf(window).state(), EngineState::Paused, 5000);
        long pausedAt = -1;
        QTRY_VERIFY_WITH_TIMEOUT(
            (pausedAt = loggedDecision(SessionEventType::Paused, RunCause::OperatorPause)) >= 0,
            5000);
        QTRY_VERIFY_WITH_TIMEOUT(team()->tick == pausedAt && allStopped(), 5000);
        QTRY_COMPARE_WITH_TIMEOUT(status->stateText(), QStringLiteral("paused by the operator"),
                                  5000);
        // Only to see that nothing happens meanwhile: longer than one drive (about 1.5 s of wall
        // time per cell at robotsim's time scale 2), so a decision made while paused would show.
        QTest::qWait(2000);
        QCOMPARE(team()->tick, pausedAt);
        QCOMPARE(team()->run, 1);
        QVERIFY(allStopped());
        QCOMPARE(rigOf(window).state(), EngineState::Paused);
        QTRY_COMPARE(window.controls()->startButton()->text(), QStringLiteral("Resume"));
        shoot(window, QStringLiteral("walkthrough-1b-paused.png"));
        QTest::mouseClick(window.controls()->startButton(), Qt::LeftButton);
        QTRY_COMPARE_WITH_TIMEOUT(rigOf(window).state(), EngineState::Running, 5000);
        QTRY_VERIFY_WITH_TIMEOUT(team()->tick > pausedAt, 20000);
        QCOMPARE(team()->run, 1);
        QTRY_VERIFY_WITH_TIMEOUT((rigOf(window).flushRecording(),
                                  fileBytes(events).contains("resumed cause=operator-pause")),
                                 5000);
        QTRY_VERIFY_WITH_TIMEOUT(status->stateText() == QStringLiteral("running") && away(), 30000);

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
        // The cells are named as the arena's rings are read (RigSnapshot's placement text).
        QVERIFY2(window.banner()->text().contains(QStringLiteral("(row, column)")),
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
        // The snapshots come at most 30 a second, after the legs' signals: wait for the picture.
        const auto inTrial2 = [&] {
            return std::all_of(team()->robots.begin(), team()->robots.end(),
                               [](const RobotSnapshot& r) { return r.trial >= 2 || r.finished; });
        };
        QTRY_VERIFY_WITH_TIMEOUT(inTrial2(), 10000);
        shoot(window, QStringLiteral("walkthrough-8-trial-finished.png"));
        // The recovery in place is recorded: events.log has the accepted placement.
        rigOf(window).flushRecording();
        const QString log = QString::fromUtf8(fileBytes(events));
        static const QRegularExpression accepted(
            QStringLiteral("^\\S+ placement-accepted cause=placement decision=\\d+"),
            QRegularExpression::MultilineOption);
        QVERIFY2(log.contains(accepted), qPrintable(log));

        // 9. Stop (asked first), then the session resumed (issue 27: a hardware run stopped at
        // decision N resumes at N): the same run 1, at decision N exactly, and on past it. robotsim
        // keeps each robot where it stood, so no placement holds it.
        asked.clear();
        QPushButton* const stopButton = controlButton(window, QStringLiteral("Stop"));
        QVERIFY(stopButton && stopButton->isEnabled());
        QTest::mouseClick(stopButton, Qt::LeftButton);
        QCOMPARE(asked, QStringList{QStringLiteral("Stop the run?")});
        QTRY_COMPARE_WITH_TIMEOUT(rigOf(window).state(), EngineState::Stopped, 15000);
        long stoppedAt = -1;
        QTRY_VERIFY_WITH_TIMEOUT(
            (stoppedAt = loggedDecision(SessionEventType::Stopped, RunCause::OperatorStop)) > 0,
            5000);
        QSignalSpy resumed(&rigOf(window), &RigBackend::sessionResumed);
        QSignalSpy messages(window.statusBar(), &QStatusBar::messageChanged);
        const auto messagesText = [&] {
            QStringList all;
            for (const QList<QVariant>& m : messages)
                all << m.at(0).toString();
            return all.join(QStringLiteral(" / "));
        };
        window.resumeSession(o.recordDir);
        QTRY_COMPARE_WITH_TIMEOUT(resumed.count(), 1, 10000);
        QCOMPARE(resumed.first().at(1).toInt(), 1);
        QVERIFY2(resumed.first().at(2).value<long>() == stoppedAt,
                 qPrintable(QStringLiteral("stopped at %1, resumed at %2")
                                .arg(stoppedAt)
                                .arg(resumed.first().at(2).value<long>())));
        // The status bar says so: "Resumed run 1 of <folder> on the rig (hardware) at decision N".
        const QString resumedText = QStringLiteral(" at decision %1").arg(stoppedAt);
        QTRY_VERIFY2(
            window.statusBar()->currentMessage().startsWith(QStringLiteral("Resumed run 1 ")) &&
                window.statusBar()->currentMessage().endsWith(resumedText),
            qPrintable(messagesText()));
        QTRY_COMPARE_WITH_TIMEOUT(rigOf(window).state(), EngineState::Running, 10000);
        QTRY_VERIFY_WITH_TIMEOUT(team()->run == 1 && team()->tick > stoppedAt, 30000);
        QVERIFY(!team()->holds(RunCause::Placement));
        shoot(window, QStringLiteral("walkthrough-9-resumed-after-stop.png"));
        window.stop(); // asked: yes
        QTRY_COMPARE_WITH_TIMEOUT(rigOf(window).state(), EngineState::Stopped, 15000);
    }
};

QTEST_MAIN(OperatorWalkthroughTest)
#include "OperatorWalkthroughTest.moc"
