// The replay window driven as an operator drives it, by mouse and keyboard on the real widgets: a
// two-run session opened, Play clicked and clicked again, a click on the timeline's groove, a
// click on a trial's mark, the mark's tooltip read by hovering, Step back clicked, the Left key,
// Space to play, and the other run chosen with the keyboard. After each, the arena, the robots
// table and the world models are held against an independent replay of the recording and against
// the run as it was recorded. Run by ctest on Xvfb with the xcb platform
// (widgets.ReplayWalkthroughTestXvfb, when xvfb-run is installed) and offscreen
// (widgets.ReplayWalkthroughTest), and by CI's walkthrough stage (scripts/walkthrough.sh).
#include "ArenaView.h"
#include "LearningCurvesView.h"
#include "ReplayTimeline.h"
#include "ReplayWindow.h"
#include "RobotsTableModel.h"
#include "WorldModelView.h"
#include "WorldModelsPanel.h"
#include "experiment/TrialStatistics.h"
#include "support/ReplaySession.h"

#include <QChart>
#include <QComboBox>
#include <QDir>
#include <QGuiApplication>
#include <QLineSeries>
#include <QPixmap>
#include <QPushButton>
#include <QScreen>
#include <QTableView>
#include <QTemporaryDir>
#include <QTest>
#include <QToolTip>
#include <cstdlib>
#include <map>

using namespace coopdyna;
using namespace coopdyna::testing;

namespace {

const QString kMaze = QStringLiteral(COOPDYNA_MAZE_DIR "/paper-two-robots.maze");

// A cell as the robots table writes it.
QString shownCell(Cell c) {
    return QStringLiteral("(%1, %2)").arg(c.row).arg(c.col);
}

// What the window shows at the decision it says it shows, against the recording replayed
// independently (RunReplay) and the run as recorded: the arena's robots, the robots table's cells
// (as drawn in the table view) and each world model's knowledge.
QString differenceFromRecording(ReplayWindow& w, const RecordedReplayRun& recorded) {
    const long k = w.shown();
    const TeamSnapshotPtr team = w.arenaView()->team();
    if (!team) return QStringLiteral("no team shown");
    const Recording& recording = w.recording();
    const RecordedRun& run = recording.runs[w.run()];
    replay::RunReplay truth(recording.index, run.indexRun, run.maze, run.config, "test");
    if (const std::string p = truth.seek(k); !p.empty()) return QString::fromStdString(p);
    const RobotsAt& at = recorded.at[static_cast<std::size_t>(k)];
    QAbstractItemModel* table = w.robotsTable()->model();
    if (table->rowCount() != static_cast<int>(at.cells.size()))
        return QStringLiteral("%1 rows in the robots table").arg(table->rowCount());
    for (std::size_t r = 0; r < at.cells.size(); ++r) {
        const Cell replayed = truth.executor().robots()[r].agent.position();
        if (replayed != at.cells[r])
            return QStringLiteral("decision %1: robot %2 replays at %3, was recorded at %4")
                .arg(k)
                .arg(r + 1)
                .arg(shownCell(replayed), shownCell(at.cells[r]));
        if (team->robots[r].position != replayed)
            return QStringLiteral("decision %1: the arena shows robot %2 at %3, not %4")
                .arg(k)
                .arg(r + 1)
                .arg(shownCell(team->robots[r].position), shownCell(replayed));
        const QString cell =
            table->data(table->index(static_cast<int>(r), RobotsTableModel::Position)).toString();
        if (cell != shownCell(replayed))
            return QStringLiteral("decision %1: the robots table says robot %2 is in %3, not %4")
                .arg(k)
                .arg(r + 1)
                .arg(cell, shownCell(replayed));
    }
    for (WorldModelView* v : w.worldModels()->findChildren<WorldModelView*>()) {
        RobotSnapshot expected;
        copyAgentTables(expected,
                        truth.executor().robots()[static_cast<std::size_t>(v->robot() - 1)].agent);
        if (!v->team() || v->team()->robots[static_cast<std::size_t>(v->robot() - 1)].knowledge !=
                              expected.knowledge)
            return QStringLiteral("decision %1: robot %2's world model is not the replay's")
                .arg(k)
                .arg(v->robot());
    }
    return {};
}

// Whether the learning curves draw, for each robot, a point per trial with a leg ended by the
// decision shown, at the mean steps of those legs as the run recorded them (the charts redraw a
// moment after the legs change).
bool curvesDrawnToTheMoment(ReplayWindow& w, const RecordedReplayRun& recorded) {
    TrialStatistics expected;
    std::map<std::pair<int, int>, double> want;
    for (const RecordedLeg& leg : recorded.legs)
        if (leg.decision <= w.shown()) expected.add(leg.leg);
    for (const RecordedLeg& leg : recorded.legs)
        if (leg.decision <= w.shown())
            want[{leg.leg.robot, leg.leg.trial}] =
                expected.summary(leg.leg.robot, leg.leg.trial).meanSteps;
    std::map<std::pair<int, int>, double> drawn;
    const QList<QAbstractSeries*> series = w.curves()->stepsChart()->series();
    for (QAbstractSeries* s : series) {
        const auto* line = qobject_cast<QLineSeries*>(s);
        if (!line) continue;
        const int robot = static_cast<int>(series.indexOf(s)) + 1;
        for (const QPointF& p : line->points())
            drawn[{robot, static_cast<int>(p.x())}] = p.y();
    }
    return drawn == want;
}

// The window's picture as the display shows it (xcb) or as it renders itself (offscreen), into
// $COOPDYNA_SHOTS_DIR when set.
void shoot(QWidget& w, const QString& name) {
    const QString dir = qEnvironmentVariable("COOPDYNA_SHOTS_DIR");
    if (dir.isEmpty()) return;
    QPixmap shot = QGuiApplication::platformName() == QLatin1String("xcb") && w.screen()
                       ? w.screen()->grabWindow(w.winId())
                       : w.grab();
    shot.save(QDir(dir).filePath(name));
}

} // namespace

class ReplayWalkthroughTest : public QObject {
    Q_OBJECT

private slots:
    void anOperatorGoesOverARecordedSession() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        ReplayRunSpec first;
        first.pauseAfter = 12;
        const RecordedReplayRun one = recordReplayRun(tmp.path(), kMaze, first);
        ReplayRunSpec second;
        second.run = 2;
        second.seed = 29;
        const RecordedReplayRun two = recordReplayRun(tmp.path(), kMaze, second);

        // Open: the session's last run, at its end.
        QString error;
        std::unique_ptr<ReplayWindow> w = ReplayWindow::open(tmp.path(), error);
        QVERIFY2(w, qPrintable(error));
        w->show();
        QVERIFY(QTest::qWaitForWindowExposed(w.get()));
        w->activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(w.get()));
        const long n = static_cast<long>(two.at.size()) - 1;
        QTRY_COMPARE_WITH_TIMEOUT(w->shown(), n, 10000);
        QCOMPARE(differenceFromRecording(*w, two), QString());

        // A click on the timeline's groove a third of the way in: that decision.
        ReplayTimeline* line = w->timeline();
        const long third = n / 3;
        const QPoint groove(line->xForValue(third), line->laneY(-1));
        QTest::mouseClick(line, Qt::LeftButton, {}, groove);
        QTRY_COMPARE_WITH_TIMEOUT(w->shown(), line->valueForX(groove.x()), 10000);
        QVERIFY(std::abs(w->shown() - third) <= 1);
        QCOMPARE(differenceFromRecording(*w, two), QString());

        // Play at the speed chosen from the list, then pause: the window stands where it stopped.
        w->setSpeed(64);
        QTest::mouseClick(w->playButton(), Qt::LeftButton);
        QVERIFY(w->playing());
        QTRY_VERIFY_WITH_TIMEOUT(w->shown() >= third + 10, 10000);
        QTest::mouseClick(w->playButton(), Qt::LeftButton);
        QVERIFY(!w->playing());
        QTRY_VERIFY_WITH_TIMEOUT(w->shown() == w->timeline()->value(), 5000);
        const long stopped = w->shown();
        QCOMPARE(differenceFromRecording(*w, two), QString());
        QTRY_VERIFY_WITH_TIMEOUT(curvesDrawnToTheMoment(*w, two), 5000);
        shoot(*w, QStringLiteral("replay-1-played-and-paused.png"));

        // Step back, by the button and by the Left key.
        QTest::mouseClick(w->stepBackButton(), Qt::LeftButton);
        QTRY_COMPARE_WITH_TIMEOUT(w->shown(), stopped - 1, 5000);
        QCOMPARE(differenceFromRecording(*w, two), QString());
        QTest::keyClick(w.get(), Qt::Key_Left);
        QTRY_COMPARE_WITH_TIMEOUT(w->shown(), stopped - 2, 5000);
        QCOMPARE(differenceFromRecording(*w, two), QString());

        // Trial 2's mark above the groove: hovering says what it is, a click jumps to it.
        const long trial2 = w->trialStart(2);
        QVERIFY(trial2 > 0);
        const QPoint mark(line->xForValue(trial2), line->laneY(0));
        QTest::mouseMove(line, mark);
        QTRY_VERIFY_WITH_TIMEOUT(QToolTip::isVisible() &&
                                     QToolTip::text().contains(QStringLiteral("trial 2 begins")),
                                 5000);
        QTest::mouseClick(line, Qt::LeftButton, {}, mark);
        QTRY_COMPARE_WITH_TIMEOUT(w->shown(), trial2, 5000);
        QCOMPARE(differenceFromRecording(*w, two), QString());
        QTRY_VERIFY_WITH_TIMEOUT(curvesDrawnToTheMoment(*w, two), 5000);
        QCOMPARE(w->trialBox()->currentData().toInt(), 2); // the list follows the trial shown
        shoot(*w, QStringLiteral("replay-2-trial-2.png"));

        // Space plays from there; Space again pauses.
        QTest::keyClick(w.get(), Qt::Key_Space);
        QVERIFY(w->playing());
        QTRY_VERIFY_WITH_TIMEOUT(w->shown() >= trial2 + 5, 10000);
        QTest::keyClick(w.get(), Qt::Key_Space);
        QVERIFY(!w->playing());
        QTRY_VERIFY_WITH_TIMEOUT(w->shown() == w->timeline()->value(), 5000);
        QCOMPARE(differenceFromRecording(*w, two), QString());

        // The first run, chosen with the keyboard in the run list: its end, then its pause mark.
        w->runBox()->setFocus();
        QTest::keyClick(w->runBox(), Qt::Key_Up);
        QCOMPARE(w->runBox()->currentIndex(), 0);
        QCOMPARE(w->run(), std::size_t(0));
        QTRY_COMPARE_WITH_TIMEOUT(w->shown(), static_cast<long>(one.at.size()) - 1, 10000);
        QCOMPARE(differenceFromRecording(*w, one), QString());
        const QPoint pause(line->xForValue(12), line->laneY(0));
        QVERIFY2(line->toolTipAt(pause).contains(QStringLiteral("paused at tick 12")),
                 qPrintable(line->toolTipAt(pause)));
        QTest::mouseClick(line, Qt::LeftButton, {}, pause);
        QTRY_COMPARE_WITH_TIMEOUT(w->shown(), 12L, 5000);
        QCOMPARE(differenceFromRecording(*w, one), QString());
        QTRY_VERIFY_WITH_TIMEOUT(curvesDrawnToTheMoment(*w, one), 5000);
        shoot(*w, QStringLiteral("replay-3-run-1-pause.png"));
    }
};

QTEST_MAIN(ReplayWalkthroughTest)
#include "ReplayWalkthroughTest.moc"
