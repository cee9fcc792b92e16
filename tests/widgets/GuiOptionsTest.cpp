// The GUI's command line: good options pass, bad ones are refused with a message naming them.
#include "GuiOptions.h"

#include "NoticeBanner.h"
#include "RunCauseText.h"
#include "TeamSnapshot.h"

#include <QSet>
#include <QTemporaryDir>
#include <QTest>

using namespace coopdyna;

class GuiOptionsTest : public QObject {
    Q_OBJECT

private slots:
    void defaultsOpenTheSimulatedRig() {
        const GuiOptionsParse p = parseGuiOptions({"coopdyna"});
        QVERIFY(p.options.has_value());
        QCOMPARE(p.options->rig, QStringLiteral("sim"));
        QVERIFY(p.options->maze.isEmpty());
        QVERIFY(!p.options->autostart);
        QVERIFY(!p.options->quitWhenFinished);
    }

    // `--planning auto` is the rig's (fixed K is the default); the grid refuses it (above).
    void planningAutoIsTakenForTheRig() {
        QVERIFY(!parseGuiOptions({"coopdyna"}).options->planningAuto);
        QVERIFY(!parseGuiOptions({"coopdyna", "--planning", "fixed"}).options->planningAuto);
        const GuiOptionsParse p = parseGuiOptions({"coopdyna", "--planning", "auto"});
        QVERIFY2(p.options.has_value(), qPrintable(p.error));
        QVERIFY(p.options->planningAuto);
    }

    void acceptsTheFullCommandLine() {
        QTemporaryDir tmp;
        const QString cal = tmp.filePath("cal.json");
        const QString robots = tmp.filePath("robots.json");
        for (const QString& f : {cal, robots}) {
            QFile file(f);
            QVERIFY(file.open(QIODevice::WriteOnly));
            file.write("{}");
        }
        const GuiOptionsParse p = parseGuiOptions(
            {"coopdyna", "--rig", "hardware", "--camera", "0", "--serial", "/dev/ttyUSB0",
             "--calibration", cal, "--robots-config", robots, "--record-dir", tmp.filePath("s"),
             "--autostart", "--quit-when-finished", "--speed", "max", "--screenshot",
             tmp.filePath("shot.png")});
        QVERIFY2(p.options.has_value(), qPrintable(p.error));
        QCOMPARE(p.options->rig, QStringLiteral("hardware"));
        QCOMPARE(p.options->camera, QStringLiteral("0"));
        QCOMPARE(*p.options->speed, 0.0);
        QVERIFY(p.options->autostart);
        QVERIFY(p.options->quitWhenFinished);
    }

    void refusesBadOptionsNamingThem_data() {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<QString>("mentions");
        QTest::newRow("rig") << QStringList{"coopdyna", "--rig", "robots"} << "--rig robots";
        QTest::newRow("calibration")
            << QStringList{"coopdyna", "--calibration", "/nonexistent/cal.json"}
            << "/nonexistent/cal.json";
        QTest::newRow("maze") << QStringList{"coopdyna", "--maze", "/nonexistent.maze"} << "--maze";
        QTest::newRow("camera file")
            << QStringList{"coopdyna", "--camera", "/nonexistent/video.avi"} << "--camera";
        QTest::newRow("speed") << QStringList{"coopdyna", "--speed", "-3"} << "--speed";
        QTest::newRow("unknown") << QStringList{"coopdyna", "--frobnicate"} << "frobnicate";
        QTest::newRow("resume") << QStringList{"coopdyna", "--resume", "/nonexistent/session"}
                                << "--resume /nonexistent/session: not a session folder";
        QTest::newRow("screenshot dir")
            << QStringList{"coopdyna", "--screenshot", "/nonexistent/dir/a.png"} << "--screenshot";
        QTest::newRow("planning") << QStringList{"coopdyna", "--planning", "often"}
                                  << "--planning often: must be fixed or auto";
        QTest::newRow("run without replay")
            << QStringList{"coopdyna", "--run", "2"} << "--run N picks the run to play back";
        QTest::newRow("run not a number")
            << QStringList{"coopdyna", "--replay", "/tmp", "--run", "two"}
            << "--run two: must be a run number";
        QTest::newRow("run zero") << QStringList{"coopdyna", "--replay", "/tmp", "--run", "0"}
                                  << "--run 0: must be a run number";
        QTest::newRow("planning auto on the grid")
            << QStringList{"coopdyna", "--grid", "--planning", "auto"}
            << "--planning auto: only on the rig";
    }

    void refusesBadOptionsNamingThem() {
        QFETCH(QStringList, args);
        QFETCH(QString, mentions);
        const GuiOptionsParse p = parseGuiOptions(args);
        QVERIFY(!p.options.has_value());
        QVERIFY2(p.error.contains(mentions), qPrintable(p.error));
    }

    // --resume SESSION records into SESSION: another --record-dir is refused.
    void resumeRecordsIntoTheResumedSession() {
        QTemporaryDir tmp;
        const GuiOptionsParse ok = parseGuiOptions({"coopdyna", "--resume", tmp.path()});
        QVERIFY2(ok.options.has_value(), qPrintable(ok.error));
        QCOMPARE(ok.options->resume, tmp.path());
        QCOMPARE(ok.options->recordDir, tmp.path());
        const GuiOptionsParse other = parseGuiOptions(
            {"coopdyna", "--resume", tmp.path(), "--record-dir", tmp.filePath("x")});
        QVERIFY(!other.options.has_value());
        QVERIFY2(other.error.contains("--record-dir"), qPrintable(other.error));
    }

    // --replay SESSION --run N plays back run N; without --run the window takes the last.
    void replayTakesTheRunToPlayBack() {
        QTemporaryDir tmp;
        const GuiOptionsParse last = parseGuiOptions({"coopdyna", "--replay", tmp.path()});
        QVERIFY2(last.options.has_value(), qPrintable(last.error));
        QCOMPARE(last.options->replay, tmp.path());
        QVERIFY(!last.options->replayRun.has_value());
        const GuiOptionsParse second =
            parseGuiOptions({"coopdyna", "--replay", tmp.path(), "--run", "2"});
        QVERIFY2(second.options.has_value(), qPrintable(second.error));
        QCOMPARE(second.options->replayRun, std::optional<int>(2));
    }

    // --help tells the truth: with no options the window opens the simulated rig; the grid
    // executor is an option.
    void helpSaysItOpensTheSimulatedRig() {
        const GuiOptionsParse help = parseGuiOptions({"coopdyna", "--help"}, "1.0");
        QVERIFY(!help.output.isEmpty());
        QVERIFY2(help.output.contains("on the simulated rig"), qPrintable(help.output));
        QVERIFY(!help.output.contains("in the grid executor"));
        QVERIFY(help.output.contains("--grid"));
    }

    // The state label's words come from the typed cause, one text per state and cause: the
    // hardware rig's Pause says it stopped the run, the rig's faults are named together.
    void theStateLabelIsWrittenFromTheTypedCause() {
        QCOMPARE(runStateText(EngineState::Stopped, RunCause::HardwarePause, {}).text,
                 QStringLiteral("stopped: Pause stops a run on the hardware rig"));
        QCOMPARE(runStateText(EngineState::Stopped, std::nullopt, {}).text,
                 QStringLiteral("stopped by the operator"));
        QCOMPARE(runStateText(EngineState::Paused, std::nullopt, {}).text,
                 QStringLiteral("paused by the operator"));
        QCOMPARE(runStateText(EngineState::EmergencyStopped, std::nullopt, {}).text,
                 QStringLiteral("E-STOP: robots stopped"));
        const RunStateText held =
            runStateText(EngineState::Running, std::nullopt,
                         {{RunCause::CameraGone, "no frames from cam0"}, {RunCause::LinkLost, {}}});
        QCOMPARE(held.text, QStringLiteral("paused: camera gone + radio link lost"));
        QVERIFY(held.tip.contains(QStringLiteral("Camera gone: no frames from cam0")) &&
                held.tip.contains(QStringLiteral("Radio link lost")));
        QCOMPARE(runStateText(EngineState::Running, std::nullopt, {}).text,
                 QStringLiteral("running"));
        // Every cause has its words and every banner key its own name.
        QSet<QString> names;
        for (const RunCause c : kAllRunCauses) {
            QVERIFY(!runCauseTitle(c).isEmpty() && runCauseTitle(c) != QStringLiteral("?"));
            names.insert(noticeKeyName(c));
        }
        for (const WindowCause c : kAllWindowCauses)
            names.insert(noticeKeyName(c));
        QCOMPARE(names.size(), qsizetype(std::size(kAllRunCauses) + std::size(kAllWindowCauses)));
        QVERIFY(!names.contains(QStringLiteral("?")));
    }

    // One line per active cause, all listed: a repeat with the same text changes nothing (false),
    // a new text for a listed cause replaces its line (counted once), a cleared cause's line goes.
    void theBannerListsEachActiveCauseOnce() {
        NoticeBanner banner;
        QVERIFY(banner.report(RunCause::LinkLost, "port gone"));
        QVERIFY(!banner.report(RunCause::LinkLost, "port gone"));
        QVERIFY(banner.report(RunCause::CameraGone, "camera gone"));
        QCOMPARE(banner.reportCount(), 2);
        QCOMPARE(banner.text(), QStringLiteral("port gone\ncamera gone"));
        QVERIFY(banner.report(RunCause::LinkLost, "port gone again")); // replaced, not stacked
        QCOMPARE(banner.reportCount(), 2);
        QCOMPARE(banner.text(), QStringLiteral("port gone again\ncamera gone"));
        banner.clearCause(RunCause::LinkLost);
        QVERIFY(banner.causes() == std::vector<NoticeKey>{RunCause::CameraGone});
        QCOMPARE(banner.text(), QStringLiteral("camera gone"));
        QVERIFY(banner.report(RunCause::LinkLost, "port gone a second time"));
        QCOMPARE(banner.reportCount(), 3);
        QCOMPARE(banner.text(), QStringLiteral("camera gone\nport gone a second time"));
        banner.clearCause(RunCause::CameraGone);
        banner.clearCause(RunCause::LinkLost);
        QVERIFY(banner.isHidden());
        banner.report(WindowCause::RefusedEdit, "cannot edit");
        banner.report(WindowCause::RefusedStop, "nothing to stop");
        banner.report(RunCause::CameraGone, "camera gone");
        banner.clearRefusals();
        QVERIFY(banner.causes() == std::vector<NoticeKey>{RunCause::CameraGone});
    }
};

QTEST_MAIN(GuiOptionsTest)
#include "GuiOptionsTest.moc"
