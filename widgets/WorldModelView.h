// One robot's world model top-down (paper, Figure 5): what it knows, its policy arrows, its goal
// once known, and optionally one evaluation function as a heat map.
#pragma once

#include "TeamSnapshot.h"

#include <QStringList>
#include <QTransform>
#include <QWidget>
#include <optional>

namespace coopdyna {

class WorldModelView : public QWidget {
    Q_OBJECT
public:
    explicit WorldModelView(int robot, QWidget* parent = nullptr);

    int robot() const { return robot_; }
    void setTeam(TeamSnapshotPtr team);
    const TeamSnapshotPtr& team() const { return team_; }
    // nullopt: no heat map.
    void setHeatMap(std::optional<Leg> leg);
    std::optional<Leg> heatMap() const { return heatMap_; }

    // Ground metres -> widget pixels as drawn (for picking and tests).
    QTransform groundToWidget() const;
    // The header as drawn at the current width (issue 27: one line was cut to "Robot 1 · trial
    // 5, …"): the robot on the first line, its trial and leg on the second, each elided only if it
    // does not fit even so; the tooltip has both in full.
    QStringList headerLines() const;
    QString headerText() const;

    // However small a cell is drawn, the robot's disc and the goal and home markers are at least
    // this size (px).
    static constexpr double kMinRobotRadiusPx = 4;
    static constexpr double kMinMarkerPx = 9;

    QSize sizeHint() const override { return {260, 220}; }
    bool hasHeightForWidth() const override { return true; }
    int heightForWidth(int w) const override;

signals:
    // A double click: the panel shows this robot's model large.
    void enlargeRequested(int robot);

protected:
    void paintEvent(QPaintEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;

private:
    const RobotSnapshot* robotSnapshot() const;

    int robot_;
    TeamSnapshotPtr team_;
    std::optional<Leg> heatMap_ = Leg::Forward;
};

} // namespace coopdyna
