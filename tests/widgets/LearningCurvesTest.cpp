// The learning curves' numbers: steps per trial are the mean of the trial's legs (paper, section
// 4), averaged over runs; the CSV export and the PNG export hold them; a log steps axis and the
// shortest-path reference.
#include "LearningCurvesView.h"
#include "RobotColours.h"
#include "files/MazeFile.h"

#include <QCheckBox>
#include <QFile>
#include <QGraphicsScene>
#include <QGraphicsTextItem>
#include <QImage>
#include <QLabel>
#include <QTemporaryDir>
#include <QTest>
#include <QtCharts/QChart>
#include <QtCharts/QLineSeries>
#include <QtCharts/QLogValueAxis>
#include <QtCharts/QValueAxis>

using namespace coopdyna;

namespace {

LegRecord leg(int run, int robot, int trial, Leg which, int steps, int deadlocks, int forced = 0) {
    LegRecord r;
    r.run = run;
    r.robot = robot;
    r.trial = trial;
    r.leg = which;
    r.steps = steps;
    r.deadlocks = deadlocks;
    r.forced = forced;
    return r;
}

} // namespace

class LearningCurvesTest : public QObject {
    Q_OBJECT

private slots:
    void csvHoldsTheMeansOverLegsAndRuns() {
        LearningCurvesView view;
        // Robot 1, trial 1: run 1 legs 10 and 20 (mean 15), run 2 legs 30 and 40 (mean 35) -> 25.
        // Forced steps: run 1 4 + 2, run 2 0 + 6 -> 6 per trial.
        view.addLeg(leg(1, 1, 1, Leg::Forward, 10, 1, 4));
        view.addLeg(leg(1, 1, 1, Leg::Back, 20, 3, 2));
        view.addLeg(leg(2, 1, 1, Leg::Forward, 30, 0, 0));
        view.addLeg(leg(2, 1, 1, Leg::Back, 40, 2, 6));
        // Robot 2 has only trial 2 of run 1 (one leg so far): trial 1 is empty for it.
        view.addLeg(leg(1, 2, 2, Leg::Forward, 8, 0));
        QTemporaryDir tmp;
        const QString path = tmp.filePath(QStringLiteral("curves.csv"));
        QCOMPARE(view.exportCsv(path), QString());
        QFile file(path);
        QVERIFY(file.open(QIODevice::ReadOnly | QIODevice::Text));
        const QStringList lines = QString::fromUtf8(file.readAll()).split('\n', Qt::SkipEmptyParts);
        QCOMPARE(lines.size(), 3);
        QCOMPARE(lines[0],
                 QStringLiteral("trial,robot1_steps,robot1_deadlocks,robot1_forced,robot2_steps,"
                                "robot2_deadlocks,robot2_forced"));
        const QStringList t1 = lines[1].split(',');
        QCOMPARE(t1[0], QStringLiteral("1"));
        QCOMPARE(t1[1].toDouble(), 25.0);
        QCOMPARE(t1[2].toDouble(), 3.0); // (1 + 3 + 0 + 2) / 2 runs
        QCOMPARE(t1[3].toDouble(), 6.0);
        QCOMPARE(t1[4], QString()); // robot 2 has no trial 1
        const QStringList t2 = lines[2].split(',');
        QCOMPARE(t2[4].toDouble(), 8.0);
        QCOMPARE(view.statistics().robots(), 2);
    }

    // At the smallest height the dock can give it (and the dock's default width, 620) with 16
    // robots and four-digit step counts: every axis label and title is drawn whole (Qt Charts
    // elides what does not fit with "..."), the chart names its quantity and the x axis is titled,
    // and the one legend shows all 16 robots within its height.
    void chartsAreReadableAtTheDefaultSizeWith16Robots() {
        LearningCurvesView view;
        for (int robot = 1; robot <= 16; ++robot)
            for (int trial = 1; trial <= 12; ++trial) {
                view.addLeg(leg(1, robot, trial, Leg::Forward, 1500 / trial + robot, robot % 3));
                view.addLeg(leg(1, robot, trial, Leg::Back, 1400 / trial + robot, 0));
            }
        view.resize(620, view.minimumHeight());
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        QTRY_VERIFY(view.legend()->text().count(QStringLiteral("&#9632;")) == 16);
        QTest::qWait(300); // the rebuild timer and the chart's layout
        QCoreApplication::processEvents();
        // Both with the linear steps axis and with the logarithmic one.
        for (const bool log : {false, true}) {
            view.setLogSteps(log);
            // The swapped axis' labels go with its deferred deletion.
            QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
            QCoreApplication::processEvents();
            for (QChart* chart : {view.stepsChart(), view.deadlocksChart()}) {
                QVERIFY(!chart->legend()->isVisible());
                QVERIFY(!chart->title().isEmpty()); // the quantity
                for (QAbstractAxis* axis : chart->axes(Qt::Horizontal))
                    QCOMPARE(axis->titleText(), QStringLiteral("trial"));
                int labels = 0;
                for (QGraphicsItem* item : chart->scene()->items()) {
                    const auto* text = dynamic_cast<QGraphicsTextItem*>(item);
                    if (!text || !text->isVisible()) continue;
                    const QString t = text->toPlainText();
                    QVERIFY2(!t.contains(QStringLiteral("...")) && !t.contains(QChar(0x2026)),
                             qPrintable(QStringLiteral("elided: '%1'").arg(t)));
                    labels += t.isEmpty() ? 0 : 1;
                }
                QVERIFY2(labels >= 8, qPrintable(QString::number(labels))); // ticks and titles
            }
        }
        QLabel* legend = view.legend();
        QVERIFY(legend->isVisible());
        QVERIFY2(legend->height() >= legend->heightForWidth(legend->width()),
                 qPrintable(QStringLiteral("%1 < %2")
                                .arg(legend->height())
                                .arg(legend->heightForWidth(legend->width()))));
    }

    // Issue 27: on a 64x64 maze the mean leg of trials 1-5 was 13,345 / 7,481 / 1,986 / 992 / 653
    // steps, and the linear axis drew trials 3-5 a pixel or two apart at the floor. With "log
    // steps" the axis is a QLogValueAxis and they lie apart, at the dock's default size.
    void logStepsSeparatesTheLaterTrials() {
        LearningCurvesView view;
        const double means[] = {13345, 7481, 1986, 992, 653};
        for (int t = 1; t <= 5; ++t) {
            view.addLeg(leg(1, 1, t, Leg::Forward, int(means[t - 1]), 0));
            view.addLeg(leg(1, 1, t, Leg::Back, int(means[t - 1]), 0));
        }
        view.resize(620, view.minimumHeight());
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        QChart* chart = view.stepsChart();
        const auto robot = [chart]() -> QLineSeries* {
            for (QAbstractSeries* s : chart->series())
                if (s->objectName() == QStringLiteral("robot-1")) {
                    auto* line = static_cast<QLineSeries*>(s);
                    return line->count() == 5 ? line : nullptr;
                }
            return nullptr;
        };
        QTRY_VERIFY(robot()); // the rebuild timer
        // The smallest vertical distance between trials 3, 4 and 5 as drawn.
        const auto gap = [&] {
            QCoreApplication::processEvents();
            double smallest = 1e9;
            for (int t = 3; t < 5; ++t) {
                const QPointF a = chart->mapToPosition(QPointF(t, means[t - 1]), robot());
                const QPointF b = chart->mapToPosition(QPointF(t + 1, means[t]), robot());
                smallest = std::min(smallest, std::abs(a.y() - b.y()));
            }
            return smallest;
        };
        QVERIFY(!view.logSteps());
        QVERIFY(qobject_cast<QValueAxis*>(chart->axes(Qt::Vertical).front()));
        const double linear = gap();
        QVERIFY2(linear < 4, qPrintable(QString::number(linear))); // the defect: flattened

        QTest::mouseClick(view.logStepsBox(), Qt::LeftButton);
        QVERIFY(view.logSteps());
        QCOMPARE(chart->axes(Qt::Vertical).size(), 1);
        auto* log = qobject_cast<QLogValueAxis*>(chart->axes(Qt::Vertical).front());
        QVERIFY(log);
        QVERIFY(log->min() <= 653 && log->max() >= 13345);
        QVERIFY(robot() && robot()->attachedAxes().contains(log));
        QTRY_VERIFY2(gap() >= 6, qPrintable(QString::number(gap()))); // markers apart
        QVERIFY2(gap() > 4 * linear, qPrintable(QStringLiteral("%1 vs %2").arg(gap()).arg(linear)));
        // Back to linear.
        view.setLogSteps(false);
        QVERIFY(qobject_cast<QValueAxis*>(chart->axes(Qt::Vertical).front()));
    }

    // The reference: the shortest home -> goal path. Sutton and Barto's Dyna maze says in its
    // header that it is 14; in a corridor with robot 1 at one end, robot 2 half way and the goal
    // at the other end, 9 and 5 (one dotted line each, in the robot's colour).
    void theShortestPathIsDrawnAsAReference() {
        const MazeLoad dyna = loadMazeFile(QStringLiteral(COOPDYNA_MAZE_DIR "/dyna-maze.maze"));
        QVERIFY(dyna.maze);
        QVERIFY(
            QString::fromStdString(dyna.maze->name()).endsWith(QStringLiteral("shortest path 14")));
        LearningCurvesView view;
        for (int t = 1; t <= 3; ++t)
            view.addLeg(leg(1, 1, t, Leg::Forward, 200 / t, 0));
        view.setReferenceMaze(*dyna.maze, 1);
        QCOMPARE(view.shortestPaths(), std::vector<int>{14});
        for (bool log : {false, true}) {
            view.setLogSteps(log);
            const std::vector<QLineSeries*> lines = view.referenceSeries();
            QCOMPARE(lines.size(), std::size_t(1));
            QVERIFY(lines[0]->count() >= 2);
            for (const QPointF& p : lines[0]->points())
                QCOMPARE(p.y(), 14.0);
            QCOMPARE(lines[0]->points().front().x(), 1.0);
            QVERIFY(lines[0]->points().back().x() >= 3.0); // across every trial
            QCOMPARE(lines[0]->pen().style(), Qt::DotLine);
            // Inside the axis' range, so drawn.
            const QAbstractAxis* y = view.stepsChart()->axes(Qt::Vertical).front();
            const double lo = log ? static_cast<const QLogValueAxis*>(y)->min()
                                  : static_cast<const QValueAxis*>(y)->min();
            const double hi = log ? static_cast<const QLogValueAxis*>(y)->max()
                                  : static_cast<const QValueAxis*>(y)->max();
            QVERIFY2(lo < 14 && 14 < hi, qPrintable(QStringLiteral("%1..%2").arg(lo).arg(hi)));
        }
        QVERIFY(view.legend()->text().contains(QStringLiteral("shortest path 14")));

        Maze corridor(1, 10, 0.25);
        corridor.setMarkedHome(1, Cell{0, 0});
        corridor.setMarkedHome(2, Cell{0, 4});
        corridor.setGoal({0, 9});
        view.setReferenceMaze(corridor, 2);
        QCOMPARE(view.shortestPaths(), (std::vector<int>{9, 5}));
        const std::vector<QLineSeries*> lines = view.referenceSeries();
        QCOMPARE(lines.size(), std::size_t(2));
        for (int r = 1; r <= 2; ++r) {
            QCOMPARE(lines[std::size_t(r - 1)]->points().front().y(), r == 1 ? 9.0 : 5.0);
            QCOMPARE(lines[std::size_t(r - 1)]->pen().color(), robotColour(r));
        }
        QVERIFY(view.legend()->text().contains(QStringLiteral("shortest path 5–9")));
    }

    void pngExportWritesAPicture() {
        LearningCurvesView view;
        view.resize(700, 260);
        view.addLeg(leg(1, 1, 1, Leg::Forward, 10, 1));
        QTemporaryDir tmp;
        const QString path = tmp.filePath(QStringLiteral("curves.png"));
        QCOMPARE(view.exportPng(path), QString());
        const QImage image(path);
        QCOMPARE(image.size(), QSize(700, 260));
        QVERIFY(!view.exportPng(QStringLiteral("/nonexistent/dir/c.png")).isEmpty());
    }
};

QTEST_MAIN(LearningCurvesTest)
#include "LearningCurvesTest.moc"
