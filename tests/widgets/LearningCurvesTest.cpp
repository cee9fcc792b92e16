// The learning curves' numbers: steps per trial are the mean of the trial's legs (paper, section
// 4), averaged over runs; the CSV export and the PNG export hold them.
#include "LearningCurvesView.h"

#include <QFile>
#include <QGraphicsScene>
#include <QGraphicsTextItem>
#include <QImage>
#include <QLabel>
#include <QTemporaryDir>
#include <QTest>
#include <QtCharts/QChart>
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
        QLabel* legend = view.legend();
        QVERIFY(legend->isVisible());
        QVERIFY2(legend->height() >= legend->heightForWidth(legend->width()),
                 qPrintable(QStringLiteral("%1 < %2")
                                .arg(legend->height())
                                .arg(legend->heightForWidth(legend->width()))));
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
