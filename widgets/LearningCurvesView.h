// Live learning curves: steps per trial and deadlocks per trial per robot, averaged over the
// session's runs (the paper's Figure 4 as it happens), the shortest path as a reference, a log
// scale for the steps, with CSV and PNG export.
#pragma once

#include "experiment/GridExecutor.h"
#include "experiment/TrialStatistics.h"
#include "grid/Maze.h"

#include <QWidget>
#include <vector>

class QChart;
class QChartView;
class QCheckBox;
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

    // The shortest path from each robot's home to the goal of `maze` (breadth-first,
    // engine/grid/GridDistances.h), drawn on the steps chart as a dotted reference: the fewest
    // steps a leg can take, so the fewest a trial's mean of legs can be (issue 27). One grey line
    // when all robots share it, else one per robot in its colour. The window gives it the maze a
    // run starts with.
    void setReferenceMaze(const Maze& maze, int robots);
    // Per robot (index robot - 1): steps of its shortest home -> goal path, -1 if none.
    const std::vector<int>& shortestPaths() const { return shortest_; }
    static std::vector<int> shortestPaths(const Maze& maze, int robots);
    // The steps chart's y axis logarithmic (a QLogValueAxis): on a large maze trial 1 takes tens
    // of thousands of steps and a linear axis flattens the later trials to the floor.
    void setLogSteps(bool on);
    bool logSteps() const;
    QCheckBox* logStepsBox() const { return logSteps_; }
    // The series of the reference line(s) in the steps chart (for tests).
    std::vector<QLineSeries*> referenceSeries() const;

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
    QCheckBox* logSteps_;
    std::vector<int> shortest_;
    QTimer* rebuildTimer_; // legs can end thousands of times a second: redraw at most 5 times
};

} // namespace coopdyna
