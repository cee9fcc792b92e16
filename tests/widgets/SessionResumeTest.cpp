// `coopdyna --resume SESSION`: a session recorded by the window (grid executor) is interrupted, its
// legs.csv gets a later row and a torn one, and a new window resumes it from the checkpoint: the
// tables and the trial counter are the checkpoint's, legs.csv is cut exactly like the CLI's
// --resume and ends byte-identical to an uninterrupted run's. A bad session folder is refused,
// naming the file, and changes nothing.
#include "files/SessionResume.h"

#include "MainWindow.h"
#include "NoticeBanner.h"
#include "TrialControlsPanel.h"
#include "WindowBackends.h"
#include "experiment/Checkpoint.h"
#include "files/ExperimentCheckpointFile.h"
#include "files/MazeFile.h"
#include "support/TestSettings.h"

#include <QDir>
#include <QFile>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <set>
#include <tuple>

using namespace coopdyna;

namespace {

Maze paperMaze() {
    const MazeLoad load = loadMazeFile(QStringLiteral(COOPDYNA_MAZE_DIR "/paper-two-robots.maze"));
    if (!load.maze) qFatal("%s", load.error.c_str());
    return *load.maze;
}

QByteArray readAll(const QString& path) {
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

void append(const QString& path, const QByteArray& bytes) {
    QFile f(path);
    if (f.open(QIODevice::WriteOnly | QIODevice::Append)) f.write(bytes);
}

ExperimentConfig testConfig() {
    ExperimentConfig c;
    c.mode = ExperimentMode::Cooperative;
    c.robots = 2;
    c.trials = 8;
    c.seed = 11;
    return c;
}

} // namespace

class SessionResumeTest : public QObject {
    Q_OBJECT

    QTemporaryDir tmp_;

    GuiOptions options(const QString& session) const {
        GuiOptions o;
        o.recordDir = tmp_.filePath(session);
        o.screenshot =
            tmp_.filePath(QStringLiteral("unused.png")); // no settings written, no dialogs
        o.grid = true;
        return o;
    }

    // A whole run of testConfig() recorded into `session` at full speed.
    void recordWholeRun(const QString& session) {
        GuiOptions o = options(session);
        o.speed = 0;
        MainWindow window(o, paperMaze(), QString());
        window.controls()->setConfig(testConfig());
        window.startOrResume();
        QTRY_COMPARE_WITH_TIMEOUT(gridOf(window).state(), EngineState::Finished, 60000);
    }

private slots:
    void initTestCase() {
        QVERIFY(tmp_.isValid());
        coopdyna::testing::useTestSettings();
    }

    void aRecordedSessionResumesFromItsCheckpointAndEndsAsAnUninterruptedRun() {
        const QString dir = tmp_.filePath(QStringLiteral("interrupted"));
        const QString legs = QDir(dir).filePath(QStringLiteral("legs.csv"));
        // 1. A run recorded by the window, interrupted after a few legs (the window goes away).
        {
            GuiOptions o = options(QStringLiteral("interrupted"));
            o.speed = 300;
            MainWindow window(o, paperMaze(), QString());
            window.controls()->setConfig(testConfig());
            window.startOrResume();
            QTRY_VERIFY_WITH_TIMEOUT(readAll(legs).count('\n') >= 7, 30000); // header + 6 legs
            window.pause();
            QTRY_COMPARE_WITH_TIMEOUT(gridOf(window).state(), EngineState::Paused, 5000);
        }
        const ExperimentCheckpoint checkpoint =
            loadExperimentCheckpoint(sessionCheckpointPath(dir));
        QCOMPARE(checkpoint.run, 1);
        QVERIFY(checkpoint.csvRows >= 6);
        QCOMPARE(long(readAll(legs).count('\n')) - 1, checkpoint.csvRows); // pausing checkpoints
        // What a crash can leave: a row the checkpoint does not count and a torn last line.
        append(legs, "1,2,99,back,5,0,0\n1,1,99,for");
        const QByteArray keptPrefix =
            readAll(legs).left(readLegsCsvPrefix(legs, checkpoint.csvRows).bytes);

        // The checkpoint's tables, restored independently of the window.
        GridExecutor reference(paperMaze(), testConfig(), 1);
        restoreCheckpoint(reference, checkpoint.executor, "checkpoint");
        QVERIFY(reference.ticks() > 0);
        QVERIFY(!reference.finished());

        // 2. Resumed by a new window (`--resume SESSION`).
        GuiOptions o = options(QStringLiteral("interrupted"));
        o.resume = dir;
        o.speed = 0;
        MainWindow window(o, paperMaze(), QString());
        QSignalSpy resumed(&gridOf(window), &GridBackend::sessionResumed);
        QSignalSpy snapshots(&gridOf(window), &GridBackend::snapshotReady);
        QTRY_COMPARE_WITH_TIMEOUT(resumed.count(), 1, 10000);
        QCOMPARE(resumed.first().at(1).toInt(), 1);
        QCOMPARE(resumed.first().at(2).value<long>(), reference.ticks());
        QVERIFY(window.session().traits().sessionKind == coopdyna::SessionKind::Grid);
        QCOMPARE(window.sessionDirectory(), dir);
        QCOMPARE(window.controls()->config().seed, testConfig().seed);
        QCOMPARE(window.controls()->config().trials, testConfig().trials);
        // The first picture of the resumed run is the checkpoint's: same tick, cells, trials,
        // arrows and both evaluation functions, for every robot.
        QTRY_VERIFY_WITH_TIMEOUT(!snapshots.isEmpty(), 5000);
        const TeamSnapshotPtr first = snapshots.first().at(0).value<TeamSnapshotPtr>();
        QCOMPARE(first->tick, reference.ticks());
        QCOMPARE(first->robots.size(), reference.robots().size());
        const int cells = reference.maze().shape().cellCount();
        bool someTrialPastOne = false;
        for (std::size_t r = 0; r < first->robots.size(); ++r) {
            const RobotSnapshot& shown = first->robots[r];
            const RobotRun& run = reference.robots()[r];
            QCOMPARE(shown.position, run.agent.position());
            QCOMPARE(shown.trial, run.trial);
            someTrialPastOne = someTrialPastOne || shown.trial > 1;
            QCOMPARE(shown.evaluation[0], run.agent.evaluation(Leg::Forward));
            QCOMPARE(shown.evaluation[1], run.agent.evaluation(Leg::Back));
            for (int i = 0; i < cells; ++i) {
                const std::optional<Action> a = run.agent.policy().arrow(i);
                QCOMPARE(shown.arrows[static_cast<std::size_t>(i)],
                         a ? static_cast<std::int8_t>(index(*a)) : kNoArrow);
            }
        }
        QVERIFY(someTrialPastOne); // the trial counter continues, it does not start again
        QTRY_COMPARE_WITH_TIMEOUT(gridOf(window).state(), EngineState::Finished, 60000);

        // 3. legs.csv: the kept rows first, the uncounted and torn rows gone, every row parses, no
        // leg twice, every robot's every trial and leg once.
        const QByteArray resumedCsv = readAll(legs);
        QVERIFY(resumedCsv.startsWith(keptPrefix));
        // (trial 99 is the appended row; a leg may well take 99 steps)
        QVERIFY(!resumedCsv.contains(",99,back") && !resumedCsv.contains(",99,for"));
        const long rows = long(resumedCsv.count('\n')) - 1;
        const LegsCsvPrefix all =
            readLegsCsvPrefix(legs, rows); // throws on a row that does not parse
        QVERIFY(resumedCsv.endsWith('\n'));
        std::set<std::tuple<int, int, int, int>> seen;
        for (const LegRecord& leg : all.legs) {
            QCOMPARE(leg.run, 1);
            QVERIFY2(seen.insert({leg.run, leg.robot, leg.trial, int(leg.leg)}).second,
                     "a leg recorded twice");
        }
        QCOMPARE(int(seen.size()), testConfig().robots * testConfig().trials * 2);
        QVERIFY(readAll(QDir(dir).filePath(QStringLiteral("events.log")))
                    .contains("resumed from its checkpoint"));

        // 4. The same run without the interruption records the same legs, byte for byte.
        recordWholeRun(QStringLiteral("uninterrupted"));
        QCOMPARE(resumedCsv, readAll(tmp_.filePath(QStringLiteral("uninterrupted/legs.csv"))));
    }

    void aBadSessionFolderIsRefusedNamingTheFileAndChangesNothing() {
        const QString dir = tmp_.filePath(QStringLiteral("bad"));
        recordWholeRun(QStringLiteral("bad"));
        const QString legs = QDir(dir).filePath(QStringLiteral("legs.csv"));
        const QString events = QDir(dir).filePath(QStringLiteral("events.log"));
        const QString checkpointPath = sessionCheckpointPath(dir);
        const QByteArray goodCheckpoint = readAll(checkpointPath);
        const auto refused = [&](const QString& folder, const QString& names) {
            const QByteArray legsBefore = readAll(legs), eventsBefore = readAll(events),
                             cpBefore = readAll(checkpointPath);
            MainWindow window(options(QStringLiteral("elsewhere")), paperMaze(), QString());
            QSignalSpy errors(&gridOf(window), &GridBackend::errorOccurred);
            QSignalSpy resumed(&gridOf(window), &GridBackend::sessionResumed);
            window.resumeSession(folder);
            QTRY_COMPARE_WITH_TIMEOUT(errors.count(), 1, 5000);
            const QString message = errors.first().at(1).toString();
            QVERIFY2(message.contains(names), qPrintable(message));
            QVERIFY2(window.banner()->text().contains(names), qPrintable(window.banner()->text()));
            QTest::qWait(100);
            QCOMPARE(resumed.count(), 0);
            QCOMPARE(gridOf(window).state(), EngineState::Idle);
            QCOMPARE(window.sessionDirectory(), tmp_.filePath(QStringLiteral("elsewhere")));
            QCOMPARE(readAll(legs), legsBefore);
            QCOMPARE(readAll(events), eventsBefore);
            QCOMPARE(readAll(checkpointPath), cpBefore);
        };
        // No such folder; no checkpoint in it.
        refused(tmp_.filePath(QStringLiteral("no-such-session")),
                QStringLiteral("no-such-session"));
        QVERIFY(QDir().mkpath(tmp_.filePath(QStringLiteral("empty"))));
        refused(tmp_.filePath(QStringLiteral("empty")),
                QStringLiteral("empty/checkpoint.txt: no checkpoint"));
        // A checkpoint that is not one, with its position.
        {
            QFile f(checkpointPath);
            QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
            f.write("garbage\n" + goodCheckpoint.mid(goodCheckpoint.indexOf('\n') + 1));
        }
        refused(dir, QStringLiteral("checkpoint.txt:1:1"));
        // Settings that do not parse (line 2).
        {
            QByteArray text = goodCheckpoint;
            text.replace("%22trials%22%3A8", "%22trials%22%3A%22x%22");
            QVERIFY(text != goodCheckpoint);
            QFile f(checkpointPath);
            QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
            f.write(text);
        }
        refused(dir, QStringLiteral("checkpoint.txt:2:21: the run's settings: 'trials'"));
        // A good checkpoint, but legs.csv holds fewer rows than it counts.
        {
            QFile f(checkpointPath);
            QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
            f.write(goodCheckpoint);
        }
        const QByteArray fullLegs = readAll(legs);
        {
            QFile f(legs);
            QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
            f.write(fullLegs.left(fullLegs.indexOf('\n') + 1) + "1,1,1,forward,12,0,0\n");
        }
        refused(dir, QStringLiteral("legs.csv: has 1 complete rows"));
        // The run's maze is missing.
        {
            QFile f(legs);
            QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
            f.write(fullLegs);
        }
        QVERIFY(QFile::rename(QDir(dir).filePath("run-1.maze"), QDir(dir).filePath("moved.maze")));
        refused(dir, QStringLiteral("run-1.maze"));
    }
};

QTEST_MAIN(SessionResumeTest)
#include "SessionResumeTest.moc"
