#include "LearningCurvesView.h"

#include "RobotColours.h"
#include "grid/GridDistances.h"

#include <QCheckBox>
#include <QFile>
#include <QHBoxLayout>
#include <QLabel>
#include <QPainter>
#include <QPixmap>
#include <QSaveFile>
#include <QTimer>
#include <QVBoxLayout>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QLogValueAxis>
#include <QtCharts/QScatterSeries>
#include <QtCharts/QValueAxis>
#include <algorithm>
#include <cmath>

namespace coopdyna {

namespace {

QChart* makeChart(const QString& title, const QString& yTitle) {
    auto* chart = new QChart;
    chart->setTitle(title);
    // The robots' legend is shared, under both charts (LearningCurvesView::legend).
    chart->legend()->hide();
    chart->setMargins(QMargins(0, 0, 0, 0));
    chart->setBackgroundRoundness(0);
    QFont small = chart->titleFont();
    small.setBold(false);
    small.setPointSizeF(std::max(7.0, small.pointSizeF() * 0.85));
    QFont titleFont = small;
    titleFont.setBold(true);
    chart->setTitleFont(titleFont);
    chart->setToolTip(yTitle);
    auto* x = new QValueAxis;
    x->setLabelFormat(QStringLiteral("%i"));
    x->setTitleText(QObject::tr("trial"));
    x->setTitleFont(small);
    x->setLabelsFont(small);
    auto* y = new QValueAxis;
    y->setLabelFormat(QStringLiteral("%i"));
    // The chart's title names the quantity: a rotated y title would need more height than the
    // dock has, and be elided.
    y->setLabelsFont(small);
    chart->addAxis(x, Qt::AlignBottom);
    chart->addAxis(y, Qt::AlignLeft);
    return chart;
}

// The steps chart's y axis as asked: logarithmic or linear (its labels' font kept).
void useStepsAxis(QChart* chart, bool log) {
    const auto ys = chart->axes(Qt::Vertical);
    QAbstractAxis* y = ys.isEmpty() ? nullptr : ys.front();
    if (y && (y->type() == QAbstractAxis::AxisTypeLogValue) == log) return;
    const QFont labels = y ? y->labelsFont() : QFont();
    if (y) {
        chart->removeAxis(y);
        delete y;
    }
    QAbstractAxis* axis = nullptr;
    if (log) {
        auto* a = new QLogValueAxis;
        a->setBase(10);
        a->setLabelFormat(QStringLiteral("%g"));
        axis = a;
    } else {
        auto* a = new QValueAxis;
        a->setLabelFormat(QStringLiteral("%i"));
        axis = a;
    }
    axis->setLabelsFont(labels);
    chart->addAxis(axis, Qt::AlignLeft);
}

void attach(QChart* chart, QLineSeries* series) {
    chart->addSeries(series);
    for (QAbstractAxis* axis : chart->axes())
        series->attachAxis(axis);
}

// The steps chart's reference: the shortest home -> goal path, one grey line when every robot
// has the same, else one per robot in its colour; dotted.
void addReference(QChart* chart, const std::vector<int>& shortest, int trials, double& low,
                  double& top) {
    std::vector<int> known;
    for (int v : shortest)
        if (v > 0) known.push_back(v);
    if (known.empty()) return;
    const bool shared =
        std::all_of(shortest.begin(), shortest.end(), [&](int v) { return v == shortest.front(); });
    const auto line = [&](int steps, const QColor& colour, const QString& name) {
        auto* series = new QLineSeries;
        series->setObjectName(name);
        series->setName(QObject::tr("shortest path %1").arg(steps));
        QPen pen(colour);
        pen.setWidthF(1.6);
        pen.setStyle(Qt::DotLine);
        series->setPen(pen);
        series->append(1, steps);
        series->append(std::max(2, trials), steps);
        attach(chart, series);
        low = std::min(low, double(steps));
        top = std::max(top, double(steps));
    };
    if (shared) {
        line(shortest.front(), QColor(90, 90, 90), QStringLiteral("shortest-path"));
        return;
    }
    for (std::size_t i = 0; i < shortest.size(); ++i)
        if (shortest[i] > 0)
            line(shortest[i], robotColour(static_cast<int>(i) + 1),
                 QStringLiteral("shortest-path-%1").arg(i + 1));
}

void fill(QChart* chart, const TrialStatistics& stats, bool deadlocks,
          const std::vector<int>& shortest = {}, bool log = false) {
    chart->removeAllSeries();
    if (!deadlocks) useStepsAxis(chart, log);
    const int trials = std::max(1, stats.trials());
    double top = 1;
    double low = 1e300; // the smallest value shown (for the log axis)
    for (int r = 1; r <= stats.robots(); ++r) {
        auto* line = new QLineSeries;
        line->setName(QObject::tr("robot %1 (%2)").arg(r).arg(robotColourName(r)));
        line->setObjectName(QStringLiteral("robot-%1").arg(r));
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
            if (v > 0) low = std::min(low, v);
        }
        attach(chart, line);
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
        attach(chart, forced);
    }
    if (!deadlocks) addReference(chart, shortest, trials, low, top);
    const auto xs = chart->axes(Qt::Horizontal);
    const auto ys = chart->axes(Qt::Vertical);
    if (!xs.isEmpty()) {
        auto* x = static_cast<QValueAxis*>(xs.front());
        x->setRange(1, std::max(2, trials));
        x->setTickCount(std::min(std::max(2, trials), 11));
    }
    if (ys.isEmpty()) return;
    if (auto* y = qobject_cast<QLogValueAxis*>(ys.front())) {
        // A little room above and below the values; at least one power of ten inside, so that
        // the axis has a label.
        if (low > top) low = top;
        double from = std::max(0.5, low / 1.3);
        const double to = std::max(from * 2, top * 1.3);
        if (std::floor(std::log10(to)) < std::ceil(std::log10(from)))
            from = std::pow(10.0, std::floor(std::log10(from)));
        y->setRange(from, to);
        return;
    }
    if (auto* y = qobject_cast<QValueAxis*>(ys.front())) {
        // Three whole, evenly spaced labels (0, half, top): they fit the dock at its smallest
        // (applyNiceNumbers picked more ticks than the height holds, and Qt elided them all).
        const double want = std::max(2.0, top * 1.05) / 2;
        const double magnitude = std::pow(10.0, std::floor(std::log10(want)));
        double step = magnitude;
        for (const double m : {1.0, 2.0, 2.5, 5.0, 10.0})
            if (m * magnitude >= want - 1e-9) {
                step = m * magnitude;
                break;
            }
        step = std::max(1.0, std::ceil(step));
        y->setRange(0, 2 * step);
        y->setTickCount(3);
    }
}

} // namespace

LearningCurvesView::LearningCurvesView(QWidget* parent) : QWidget(parent) {
    auto* outer = new QVBoxLayout(this);
    outer->setContentsMargins(2, 2, 2, 2);
    outer->setSpacing(2);
    auto* layout = new QHBoxLayout;
    outer->addLayout(layout, 1);
    legend_ = new QLabel;
    legend_->setObjectName(QStringLiteral("curves-legend"));
    legend_->setTextFormat(Qt::RichText);
    legend_->setWordWrap(true);
    legend_->setAlignment(Qt::AlignCenter);
    legend_->setToolTip(tr("The robots' colours in both charts"));
    logSteps_ = new QCheckBox(tr("log steps"));
    logSteps_->setObjectName(QStringLiteral("curves-log-steps"));
    logSteps_->setToolTip(tr("A logarithmic steps axis: on a large maze the first trials take "
                             "thousands of steps and a linear axis flattens the later ones"));
    connect(logSteps_, &QCheckBox::toggled, this, &LearningCurvesView::rebuild);
    auto* under = new QHBoxLayout;
    under->setContentsMargins(0, 0, 0, 0);
    under->addWidget(legend_, 1);
    under->addWidget(logSteps_);
    outer->addLayout(under);
    // The smallest the dock may make it: the charts' labels, titles and the legend still fit.
    setMinimumHeight(175);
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
        v->setMinimumHeight(120);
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

void LearningCurvesView::setReferenceMaze(const Maze& maze, int robots) {
    std::vector<int> shortest = shortestPaths(maze, robots);
    if (shortest == shortest_) return;
    shortest_ = std::move(shortest);
    rebuild();
}

std::vector<int> LearningCurvesView::shortestPaths(const Maze& maze, int robots) {
    std::vector<int> out;
    if (!maze.contains(maze.goal())) return out;
    // A leg runs between the robot's home and the goal either way: one search from the goal.
    const std::vector<int> fromGoal = mazeDistances(maze, maze.goal());
    for (Cell home : robotHomes(maze, robots))
        out.push_back(maze.contains(home)
                          ? fromGoal[static_cast<std::size_t>(maze.shape().indexOf(home))]
                          : -1);
    return out;
}

void LearningCurvesView::setLogSteps(bool on) {
    logSteps_->setChecked(on);
}

bool LearningCurvesView::logSteps() const {
    return logSteps_->isChecked();
}

std::vector<QLineSeries*> LearningCurvesView::referenceSeries() const {
    std::vector<QLineSeries*> out;
    for (QAbstractSeries* s : steps_->series())
        if (s->objectName().startsWith(QStringLiteral("shortest-path")))
            out.push_back(static_cast<QLineSeries*>(s));
    return out;
}

void LearningCurvesView::rebuild() {
    fill(steps_, stats_, false, shortest_, logSteps_->isChecked());
    fill(deadlocks_, stats_, true);
    QStringList entries;
    for (int r = 1; r <= stats_.robots(); ++r)
        entries << QStringLiteral("<span style=\"color:%1\">&#9632;</span>&nbsp;%2")
                       .arg(robotColour(r).name())
                       .arg(r);
    QString text =
        entries.isEmpty() ? QString() : tr("robot ") + entries.join(QStringLiteral(" &nbsp; "));
    std::vector<int> known;
    for (int v : shortest_)
        if (v > 0) known.push_back(v);
    if (!known.empty()) {
        const auto [lo, hi] = std::minmax_element(known.begin(), known.end());
        const QString steps =
            *lo == *hi ? QString::number(*lo) : QStringLiteral("%1–%2").arg(*lo).arg(*hi);
        text += (text.isEmpty() ? QString() : QStringLiteral(" &nbsp; &nbsp; ")) +
                tr("&#8943; shortest path %1").arg(steps);
    }
    legend_->setText(text);
    legend_->setVisible(!text.isEmpty());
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
