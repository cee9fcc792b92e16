// One robot's world model top-down (paper, Figure 5): what it knows, its policy arrows, its goal
// once known, and optionally one evaluation function as a heat map.
#pragma once

#include "TeamSnapshot.h"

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

    // Ground metres -> widget pixels as drawn (for picking and tests).
    QTransform groundToWidget() const;

    QSize sizeHint() const override { return {260, 210}; }
    bool hasHeightForWidth() const override { return true; }
    int heightForWidth(int w) const override;

protected:
    void paintEvent(QPaintEvent* event) override;

private:
    int robot_;
    TeamSnapshotPtr team_;
    std::optional<Leg> heatMap_ = Leg::Forward;
};

} // namespace coopdyna
