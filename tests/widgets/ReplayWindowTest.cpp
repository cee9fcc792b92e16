// The replay window (offscreen): it opens a recorded session at its end, scrubs to a decision,
// plays on at 64x, steps back and jumps to a trial, each time showing the team the run had there.
#include "ReplayWindow.h"

#include "ArenaView.h"
#include "experiment/Checkpoint.h"
#include "files/MazeFile.h"
#include "files/RecordingFile.h"
#include "files/SessionRecorder.h"
#include "replay/RunRecording.h"

#include <QPushButton>
#include <QSignalSpy>
#include <QSlider>
#include <QTemporaryDir>
#include <QTest>

using namespace coopdyna;

namespace {

// A grid run recorded into `dir` (maze, parameters, recording.log); returns each robot's cell and
// trial after every decision (index k: after decision k; 0: the start).
struct RobotsAt {
    std::vector<Cell> cells;
    std::vector<int> trials;
};

std::vector<RobotsAt> recordSession(const QString& dir) {
    const MazeLoad load = loadMazeFile(QStringLiteral(COOPDYNA_MAZE_DIR "/paper-two-robots.maze"));
    if (!load.maze) qFatal("%s", load.error.c_str());
    ExperimentConfig config;
    config.mode = ExperimentMode::Cooperative;
    config.robots = 2;
    config.trials = 3;
    config.params.planningSteps = 20;
    config.seed = 11;
    SessionRecorder recorder(dir);
    if (!recorder.beginRun(1, *load.maze, config).isEmpty()) qFatal("cannot record");
    GridExecutor ex(*load.maze, config, 1);
    double t = 0;
    replay::RunRecording recording(1, false, recordingConfigJson(config),
                                   replay::CheckpointPolicy{20, 1L << 40, 0}, [&t] { return t; });
    ex.setObserver(&recording.observer());
    std::vector<RobotsAt> at;
    const auto now = [&] {
        RobotsAt a;
        for (const RobotRun& r : ex.robots()) {
            a.cells.push_back(r.agent.position());
            a.trials.push_back(r.trial);
        }
        return a;
    };
    at.push_back(now());
    while (!ex.finished()) {
        t += 0.5; // a decision every half second of the recording
        ex.tick();
        recording.betweenDecisions(ex);
        at.push_back(now());
    }
    recording.checkpointNow(ex);
    if (!recorder.appendRecording(recording.take()).isEmpty()) qFatal("cannot write");
    return at;
}

bool showsRobotsAt(const ReplayWindow& w, const RobotsAt& expected) {
    const TeamSnapshotPtr& team = w.arenaView()->team();
    if (!team || team->robots.size() != expected.cells.size()) return false;
    for (std::size_t r = 0; r < expected.cells.size(); ++r)
        if (team->robots[r].position != expected.cells[r]) return false;
    return true;
}

} // namespace

class ReplayWindowTest : public QObject {
    Q_OBJECT

private slots:
    void opensScrubsPlaysStepsBackAndJumpsToATrial() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const std::vector<RobotsAt> at = recordSession(tmp.path());
        const long n = static_cast<long>(at.size()) - 1;
        QString error;
        std::unique_ptr<ReplayWindow> w = ReplayWindow::open(tmp.path(), error);
        QVERIFY2(w, qPrintable(error));
        w->show();
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        QCOMPARE(w->decisions(), n);
        // Opened at the end of the run.
        QTRY_COMPARE_WITH_TIMEOUT(w->shown(), n, 10000);
        QVERIFY(showsRobotsAt(*w, at.back()));
        QCOMPARE(w->arenaView()->team()->tick, n);

        // Scrubbing: the timeline dragged to a decision shows the team there.
        const long k = n / 3;
        w->timeline()->setValue(static_cast<int>(k));
        QTRY_COMPARE_WITH_TIMEOUT(w->shown(), k, 10000);
        QVERIFY(showsRobotsAt(*w, at[static_cast<std::size_t>(k)]));

        // Playing at 64x moves on (32 decisions a second at this recording's pace) until paused.
        w->setSpeed(64);
        w->play();
        QVERIFY(w->playing());
        QTRY_VERIFY_WITH_TIMEOUT(w->shown() >= k + 10, 10000);
        w->pause();
        QVERIFY(!w->playing());
        QTRY_VERIFY_WITH_TIMEOUT(w->shown() == w->timeline()->value(), 5000);
        const long stopped = w->shown();
        QVERIFY(showsRobotsAt(*w, at[static_cast<std::size_t>(stopped)]));

        // One step back.
        w->step(-1);
        QTRY_COMPARE_WITH_TIMEOUT(w->shown(), stopped - 1, 5000);
        QVERIFY(showsRobotsAt(*w, at[static_cast<std::size_t>(stopped - 1)]));

        // A jump to trial 2: its first decision, drawn from a team whose leading robot is on it.
        const long second = w->trialStart(2);
        QVERIFY(second > 0);
        w->jumpToTrial(2);
        QTRY_COMPARE_WITH_TIMEOUT(w->shown(), second, 5000);
        const RobotsAt& before = at[static_cast<std::size_t>(second - 1)];
        QCOMPARE(*std::max_element(before.trials.begin(), before.trials.end()), 2);
        QVERIFY(showsRobotsAt(*w, at[static_cast<std::size_t>(second)]));

        // Nothing in it starts, stops or edits a run.
        for (QPushButton* b : w->findChildren<QPushButton*>())
            QVERIFY2(!b->text().contains(QStringLiteral("Start")) &&
                         !b->text().contains(QStringLiteral("Stop")),
                     qPrintable(b->text()));
    }

    void aSessionWithoutARecordingSaysWhatIsMissing() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        recordSession(tmp.path());
        QVERIFY(QFile::remove(recordingPath(tmp.path())));
        QString error;
        QVERIFY(!ReplayWindow::open(tmp.path(), error));
        QVERIFY2(error.contains(QStringLiteral("recorded before the replay format")),
                 qPrintable(error));
    }
};

QTEST_MAIN(ReplayWindowTest)
#include "ReplayWindowTest.moc"
