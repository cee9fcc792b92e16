// The learning curves' numbers: steps per trial are the mean of the trial's legs (paper, section
// 4), averaged over runs; the CSV export and the PNG export hold them.
#include "LearningCurvesView.h"

#include <QFile>
#include <QImage>
#include <QTemporaryDir>
#include <QTest>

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
