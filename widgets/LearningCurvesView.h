// Live learning curves: steps per trial and deadlocks per trial per robot, averaged over the
// session's runs (the paper's Figure 4 as it happens), with CSV and PNG export.
#pragma once

#include "experiment/GridExecutor.h"
#include "experiment/TrialStatistics.h"

#include <QWidget>
#include <vector>

class QChart;
class QChartView;
class QLineSeries;
class QValueAxis;
class QTimer;
class QLabel;

namespace coopdyna {

class LearningCurvesView : public QWidget {
    Q_OBJECT
public:
    explicit LearningCurvesView(QWidget* parent = nullptr);

    void addLeg(const LegRecord& leg);
    void clear();
    const TrialStatistics& statistics() const { return stats_; }
    // One legend for both charts under them (a swatch and the robot's number each, wrapped): 16
    // robots fit at the dock's default size, where two legends of "robot N (colour)" did not.
    QLabel* legend() const { return legend_; }
    QChart* stepsChart() const { return steps_; }
    QChart* deadlocksChart() const { return deadlocks_; }

    // The curves as a table: `trial,robot1_steps,robot1_deadlocks,...`. Returns an error or "".
    QString exportCsv(const QString& path) const;
    QString exportPng(const QString& path);

private:
    void rebuild();
    void scheduleRebuild();

    TrialStatistics stats_;
    QChart* steps_;
    QChart* deadlocks_;
    QChartView* stepsView_;
    QChartView* deadlocksView_;
    QLabel* legend_;
    QTimer* rebuildTimer_; // legs can end thousands of times a second: redraw at most 5 times
};

} // namespace coopdyna
