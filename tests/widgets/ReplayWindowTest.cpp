// The replay window (offscreen): it opens a recorded session at its end, scrubs to a decision,
// plays on at 64x, steps back and jumps to a trial, each time showing the team the run had there;
// its world models, robots table and learning curves show that moment; its timeline marks the
// run's trials, leg ends, deadlocks, maze change, pause, fault and E-STOP where they happened; each
// run of a session can be chosen.
#include "ReplayWindow.h"

#include "ArenaView.h"
#include "LearningCurvesView.h"
#include "ReplayTimeline.h"
#include "RobotsTableModel.h"
#include "WorldModelView.h"
#include "WorldModelsPanel.h"
#include "experiment/TrialStatistics.h"
#include "files/SessionEventLog.h"
#include "support/ReplaySession.h"

#include <QComboBox>
#include <QDir>
#include <QFile>
#include <QPushButton>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

using namespace coopdyna;
using namespace coopdyna::testing;

namespace {

const QString kMaze = QStringLiteral(COOPDYNA_MAZE_DIR "/paper-two-robots.maze");

// A cell as the robots table writes it.
QString shownCell(Cell c) {
    return QStringLiteral("(%1, %2)").arg(c.row).arg(c.col);
}

bool showsRobotsAt(const ReplayWindow& w, const RobotsAt& expected) {
    const TeamSnapshotPtr& team = w.arenaView()->team();
    if (!team || team->robots.size() != expected.cells.size()) return false;
    for (std::size_t r = 0; r < expected.cells.size(); ++r)
        if (team->robots[r].position != expected.cells[r]) return false;
    return true;
}

// Appends `event` at `time` to the session's events.log (as a rig's recorder would write it).
void appendEvent(const QString& dir, const QDateTime& time, const SessionEvent& event) {
    QFile f(QDir(dir).filePath(QStringLiteral("events.log")));
    if (!f.open(QIODevice::Append | QIODevice::Text)) qFatal("cannot append to events.log");
    f.write((time.toString(Qt::ISODateWithMs) + ' ' + formatSessionEvent(event) + '\n').toUtf8());
}

QDateTime runStarted(const QString& dir) {
    for (const SessionEventLine& e :
         loadSessionEvents(QDir(dir).filePath(QStringLiteral("events.log"))))
        if (e.event.type == SessionEventType::Started) return e.time;
    qFatal("no started event");
    return {};
}

std::vector<const RecordingMark*> marksOf(const RunTimeline& t, RecordingMarkKind kind) {
    std::vector<const RecordingMark*> out;
    for (const RecordingMark& m : t.marks)
        if (m.kind == kind) out.push_back(&m);
    return out;
}

} // namespace

class ReplayWindowTest : public QObject {
    Q_OBJECT

private slots:
    void opensScrubsPlaysStepsBackAndJumpsToATrial() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const std::vector<RobotsAt> at = recordReplayRun(tmp.path(), kMaze, {}).at;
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

    // The world models, the robots table and the learning curves show the moment shown: each
    // robot's model and cell as the run's replay has them there, and the legs ended by then.
    void theWorldModelsRobotsTableAndCurvesShowTheMoment() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const RecordedReplayRun rec = recordReplayRun(tmp.path(), kMaze, {});
        const long n = static_cast<long>(rec.at.size()) - 1;
        QVERIFY(rec.legs.size() >= 6); // 2 robots x 3 trials x 2 legs
        QString error;
        std::unique_ptr<ReplayWindow> w = ReplayWindow::open(tmp.path(), error);
        QVERIFY2(w, qPrintable(error));
        w->show();
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        // An independent replay of the same recording, to hold the window against.
        const Recording& recording = w->recording();
        const RecordedRun& run = recording.runs[w->run()];
        replay::RunReplay truth(recording.index, run.indexRun, run.maze, run.config, "test");
        // The moments: the start, before and after a leg ended mid-run, and the end.
        const long legEnd = rec.legs[rec.legs.size() / 2].decision;
        for (long k : {0L, legEnd - 1, legEnd, n / 2, n}) {
            w->seekTo(k);
            QTRY_COMPARE_WITH_TIMEOUT(w->shown(), k, 10000);
            QCOMPARE(truth.seek(k), std::string());
            const TeamSnapshotPtr team = w->arenaView()->team();
            QVERIFY(team);
            // World models: one per robot, each the shown team, its knowledge the replay's.
            const QList<WorldModelView*> views = w->worldModels()->findChildren<WorldModelView*>();
            QCOMPARE(views.size(), 2);
            for (WorldModelView* v : views) {
                QVERIFY(v->team() == team);
                RobotSnapshot expected;
                copyAgentTables(
                    expected,
                    truth.executor().robots()[static_cast<std::size_t>(v->robot() - 1)].agent);
                QVERIFY(team->robots[static_cast<std::size_t>(v->robot() - 1)].knowledge ==
                        expected.knowledge);
            }
            // The robots table: each robot's cell, as the recorded run had it after decision k.
            RobotsTableModel* table = w->robotsModel();
            QCOMPARE(table->rowCount(), 2);
            for (int r = 0; r < 2; ++r)
                QCOMPARE(
                    table->data(table->index(r, RobotsTableModel::Position)).toString(),
                    shownCell(
                        rec.at[static_cast<std::size_t>(k)].cells[static_cast<std::size_t>(r)]));
            // The curves: the legs that had ended after decision k, no more, no fewer.
            TrialStatistics expected;
            std::size_t ended = 0;
            for (const RecordedLeg& leg : rec.legs)
                if (leg.decision <= k) {
                    expected.add(leg.leg);
                    ++ended;
                }
            QCOMPARE(w->curveLegs().size(), ended);
            const TrialStatistics& shown = w->curves()->statistics();
            QCOMPARE(shown.trials(), expected.trials());
            for (int robot = 1; robot <= 2; ++robot)
                for (int trial = 1; trial <= 3; ++trial) {
                    QCOMPARE(shown.summary(robot, trial).runs, expected.summary(robot, trial).runs);
                    QCOMPARE(shown.summary(robot, trial).meanSteps,
                             expected.summary(robot, trial).meanSteps);
                }
        }
    }

    // Trials, leg ends, deadlocks and the maze change come from recording.log; the pause (by its
    // tick), the camera fault (by its time) and the E-STOP from events.log.
    void theTimelineMarksWhatHappenedWhereItHappened() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        ReplayRunSpec spec;
        spec.changeMazeAfter = 15;
        spec.pauseAfter = 25;
        const RecordedReplayRun rec = recordReplayRun(tmp.path(), kMaze, spec);
        QCOMPARE(rec.mazeChangedAfter, 15L);
        // A fault without a decision number, 10.2 s into the run (decision k is stamped 0.5 k s):
        // it followed decision 20. An E-STOP at tick 30.
        const QDateTime started = runStarted(tmp.path());
        appendEvent(tmp.path(), started.addMSecs(10200),
                    sessionEvent(SessionEventType::Fault, RunCause::CameraGone,
                                 QStringLiteral("camera: no frames for 2 s")));
        appendEvent(tmp.path(), started.addMSecs(15500),
                    sessionEvent(SessionEventType::Paused, RunCause::EmergencyStop,
                                 QStringLiteral("E-STOP at tick 30"))
                        .with("tick", 30));
        QString error;
        std::unique_ptr<ReplayWindow> w = ReplayWindow::open(tmp.path(), error);
        QVERIFY2(w, qPrintable(error));
        const RunTimeline& t = w->runTimeline();
        QVERIFY2(t.notices.isEmpty(), qPrintable(t.notices.join('\n')));

        const auto trials = marksOf(t, RecordingMarkKind::Trial);
        QCOMPARE(trials.size(), std::size_t(3));
        for (int trial = 1; trial <= 3; ++trial) {
            QCOMPARE(trials[static_cast<std::size_t>(trial - 1)]->decision, w->trialStart(trial));
            QVERIFY(trials[static_cast<std::size_t>(trial - 1)]->text.contains(
                QStringLiteral("trial %1").arg(trial)));
        }
        const auto legs = marksOf(t, RecordingMarkKind::LegEnd);
        QCOMPARE(legs.size(), rec.legs.size());
        for (std::size_t i = 0; i < legs.size(); ++i) {
            QCOMPARE(legs[i]->decision, rec.legs[i].decision);
            QCOMPARE(legs[i]->robot, rec.legs[i].leg.robot);
            QVERIFY2(
                legs[i]->text.contains(QStringLiteral("after %1 steps").arg(rec.legs[i].leg.steps)),
                qPrintable(legs[i]->text));
        }
        // Every robot's paper deadlocks, counted in its legs, are marked (robot by robot).
        int deadlocked = 0;
        for (const RecordedLeg& leg : rec.legs)
            deadlocked += leg.leg.deadlocks;
        int marked = 0;
        for (const RecordingMark* m : marksOf(t, RecordingMarkKind::Deadlock))
            marked += static_cast<int>(m->text.count(QLatin1Char(',')) + 1);
        QCOMPARE(marked, deadlocked);

        const auto maze = marksOf(t, RecordingMarkKind::MazeChange);
        QCOMPARE(maze.size(), std::size_t(1));
        QCOMPARE(maze[0]->decision, 15L);
        const auto pauses = marksOf(t, RecordingMarkKind::Pause);
        QCOMPARE(pauses.size(), std::size_t(1));
        QCOMPARE(pauses[0]->decision, 25L);
        QVERIFY(pauses[0]->text.contains(QStringLiteral("operator-pause")));
        const auto faults = marksOf(t, RecordingMarkKind::Fault);
        QCOMPARE(faults.size(), std::size_t(1));
        QCOMPARE(faults[0]->decision, 20L);
        QVERIFY(faults[0]->text.contains(QStringLiteral("camera")));
        const auto estops = marksOf(t, RecordingMarkKind::EmergencyStop);
        QCOMPARE(estops.size(), std::size_t(1));
        QCOMPARE(estops[0]->decision, 30L);

        // On the timeline: the pause above the groove says what it is where it is drawn.
        w->show();
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        ReplayTimeline* line = w->timeline();
        QCOMPARE(line->marks().size(), t.marks.size());
        const QPoint pause(line->xForValue(25), line->laneY(0));
        QVERIFY2(line->toolTipAt(pause).contains(QStringLiteral("paused at tick 25")),
                 qPrintable(line->toolTipAt(pause)));
        QVERIFY(line->markAt(pause));
        QCOMPARE(line->markAt(pause)->value, 25L);
    }

    void eachRunOfASessionCanBeChosen() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        ReplayRunSpec first;
        const RecordedReplayRun one = recordReplayRun(tmp.path(), kMaze, first);
        ReplayRunSpec second;
        second.run = 2;
        second.seed = 29;
        second.trials = 2;
        const RecordedReplayRun two = recordReplayRun(tmp.path(), kMaze, second);
        QVERIFY(one.at.size() != two.at.size());
        QString error;
        // Without a run: the last.
        std::unique_ptr<ReplayWindow> w = ReplayWindow::open(tmp.path(), error);
        QVERIFY2(w, qPrintable(error));
        QCOMPARE(w->runBox()->count(), 2);
        QCOMPARE(w->runBox()->currentIndex(), 1);
        QCOMPARE(w->decisions(), static_cast<long>(two.at.size()) - 1);
        QTRY_COMPARE_WITH_TIMEOUT(w->shown(), w->decisions(), 10000);
        QVERIFY(showsRobotsAt(*w, two.at.back()));
        QCOMPARE(w->curveLegs().size(), two.legs.size());
        // The other run, from its end, its own marks and legs.
        w->setRun(0);
        QCOMPARE(w->decisions(), static_cast<long>(one.at.size()) - 1);
        QTRY_COMPARE_WITH_TIMEOUT(w->shown(), w->decisions(), 10000);
        QVERIFY(showsRobotsAt(*w, one.at.back()));
        QCOMPARE(w->curveLegs().size(), one.legs.size());
        QCOMPARE(w->runTimeline().legs.size(), one.legs.size());
        // --run N: that run; one the session does not have is refused, naming the runs it has.
        std::unique_ptr<ReplayWindow> w1 = ReplayWindow::open(tmp.path(), error, nullptr, 1);
        QVERIFY2(w1, qPrintable(error));
        QCOMPARE(w1->runBox()->currentIndex(), 0);
        QTRY_COMPARE_WITH_TIMEOUT(w1->shown(), static_cast<long>(one.at.size()) - 1, 10000);
        QVERIFY(showsRobotsAt(*w1, one.at.back()));
        QVERIFY(!ReplayWindow::open(tmp.path(), error, nullptr, 3));
        QVERIFY2(error.contains(QStringLiteral("no run 3 (its runs: 1, 2)")), qPrintable(error));
    }

    void aSessionWithoutARecordingSaysWhatIsMissing() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        recordReplayRun(tmp.path(), kMaze, {});
        QVERIFY(QFile::remove(recordingPath(tmp.path())));
        QString error;
        QVERIFY(!ReplayWindow::open(tmp.path(), error));
        QVERIFY2(error.contains(QStringLiteral("recorded before the replay format")),
                 qPrintable(error));
    }
};

QTEST_MAIN(ReplayWindowTest)
#include "ReplayWindowTest.moc"
