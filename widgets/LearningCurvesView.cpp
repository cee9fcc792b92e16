#include "LearningCurvesView.h"

#include "RobotColours.h"

#include <QFile>
#include <QHBoxLayout>
#include <QPainter>
#include <QPixmap>
#include <QSaveFile>
#include <QTimer>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QScatterSeries>
#include <QtCharts/QValueAxis>
#include <algorithm>
#include <cmath>

namespace coopdyna {

namespace {

QChart* makeChart(const QString& title, const QString& yTitle) {
    auto* chart = new QChart;
    chart->setTitle(title);
    chart->legend()->setAlignment(Qt::AlignBottom);
    chart->setMargins(QMargins(4, 4, 4, 4));
    chart->setBackgroundRoundness(0);
    QFont titleFont = chart->titleFont();
    titleFont.setBold(true);
    chart->setTitleFont(titleFont);
    chart->setToolTip(yTitle);
    auto* x = new QValueAxis;
    x->setLabelFormat(QStringLiteral("%i"));
    auto* y = new QValueAxis;
    y->setLabelFormat(QStringLiteral("%i"));
    chart->addAxis(x, Qt::AlignBottom);
    chart->addAxis(y, Qt::AlignLeft);
    return chart;
}

void fill(QChart* chart, const TrialStatistics& stats, bool deadlocks) {
    chart->removeAllSeries();
    const int trials = std::max(1, stats.trials());
    double top = 1;
    for (int r = 1; r <= stats.robots(); ++r) {
        auto* line = new QLineSeries;
        line->setName(QObject::tr("robot %1 (%2)").arg(r).arg(robotColourName(r)));
        QPen pen(robotColour(r));
        pen.setWidthF(2.2);
        line->setPen(pen);
        line->setPointsVisible(true);
        for (int t = 1; t <= stats.trials(); ++t) {
            const TrialSummary s = stats.summary(r, t);
            if (s.runs == 0) continue;
            const double v = deadlocks ? s.meanDeadlocks : s.meanSteps;
            line->append(t, v);
            top = std::max(top, v);
        }
        chart->addSeries(line);
        for (QAbstractAxis* axis : chart->axes())
            line->attachAxis(axis);
        if (!deadlocks) continue;
        // Dashed beside it: the steps a deadlock rule forced on the robot (not from its policy).
        auto* forced = new QLineSeries;
        forced->setName(QObject::tr("robot %1 forced steps").arg(r));
        QPen dashed(robotColour(r));
        dashed.setWidthF(1.6);
        dashed.setStyle(Qt::DashLine);
        forced->setPen(dashed);
        for (int t = 1; t <= stats.trials(); ++t) {
            const TrialSummary s = stats.summary(r, t);
            if (s.runs == 0) continue;
            forced->append(t, s.meanForced);
            top = std::max(top, s.meanForced);
        }
        chart->addSeries(forced);
        for (QAbstractAxis* axis : chart->axes())
            forced->attachAxis(axis);
    }
    const auto xs = chart->axes(Qt::Horizontal);
    const auto ys = chart->axes(Qt::Vertical);
    if (!xs.isEmpty()) {
        auto* x = static_cast<QValueAxis*>(xs.front());
        x->setRange(1, std::max(2, trials));
        x->setTickCount(std::min(std::max(2, trials), 11));
    }
    if (!ys.isEmpty()) {
        auto* y = static_cast<QValueAxis*>(ys.front());
        y->setRange(0, std::max(4.0, std::ceil(top * 1.1)));
        y->applyNiceNumbers(); // whole, evenly spaced labels
    }
}

} // namespace

LearningCurvesView::LearningCurvesView(QWidget* parent) : QWidget(parent) {
    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    steps_ = makeChart(
        tr("Steps per trial (mean of its legs)"),
        tr("steps per trial: the mean of the trial's legs (paper, section 4), averaged over runs"));
    deadlocks_ = makeChart(tr("Deadlocks per trial"),
                           tr("the paper's deadlocks (solid) and the steps a deadlock rule forced "
                              "(dashed) in the trial's legs, averaged over runs"));
    stepsView_ = new QChartView(steps_); // the view owns its chart
    deadlocksView_ = new QChartView(deadlocks_);
    for (QChartView* v : {stepsView_, deadlocksView_}) {
        v->setRenderHint(QPainter::Antialiasing);
        v->setMinimumHeight(160);
        layout->addWidget(v);
    }
    rebuildTimer_ = new QTimer(this);
    rebuildTimer_->setSingleShot(true);
    rebuildTimer_->setInterval(200);
    connect(rebuildTimer_, &QTimer::timeout, this, &LearningCurvesView::rebuild);
    rebuild();
}

void LearningCurvesView::scheduleRebuild() {
    if (!rebuildTimer_->isActive()) rebuildTimer_->start();
}

void LearningCurvesView::addLeg(const LegRecord& leg) {
    stats_.add(leg);
    scheduleRebuild();
}

void LearningCurvesView::clear() {
    stats_ = TrialStatistics{};
    rebuild();
}

void LearningCurvesView::rebuild() {
    fill(steps_, stats_, false);
    fill(deadlocks_, stats_, true);
}

QString LearningCurvesView::exportCsv(const QString& path) const {
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly | QIODevice::Text))
        return tr("%1: cannot write: %2").arg(path, file.errorString());
    QString text = QStringLiteral("trial");
    for (int r = 1; r <= stats_.robots(); ++r)
        text += QStringLiteral(",robot%1_steps,robot%1_deadlocks,robot%1_forced").arg(r);
    text += '\n';
    for (int t = 1; t <= stats_.trials(); ++t) {
        text += QString::number(t);
        for (int r = 1; r <= stats_.robots(); ++r) {
            const TrialSummary s = stats_.summary(r, t);
            if (s.runs == 0)
                text += QStringLiteral(",,,");
            else
                text += QStringLiteral(",%1,%2,%3")
                            .arg(s.meanSteps, 0, 'f', 2)
                            .arg(s.meanDeadlocks, 0, 'f', 2)
                            .arg(s.meanForced, 0, 'f', 2);
        }
        text += '\n';
    }
    file.write(text.toUtf8());
    if (!file.commit()) return tr("%1: cannot write: %2").arg(path, file.errorString());
    return {};
}

QString LearningCurvesView::exportPng(const QString& path) {
    rebuild(); // the picture shows every leg so far
    const QPixmap pixmap = grab();
    if (!pixmap.save(path, "PNG")) return tr("%1: cannot write the PNG").arg(path);
    return {};
}

} // namespace coopdyna
