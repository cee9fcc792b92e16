#include "WorldModelView.h"

#include "ArenaPainter.h"
#include "RobotColours.h"

#include <QPainter>

namespace coopdyna {

namespace {
constexpr int kTitleHeight = 22;
}

WorldModelView::WorldModelView(int robot, QWidget* parent) : QWidget(parent), robot_(robot) {
    setMinimumSize(110, 100);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Preferred);
}

void WorldModelView::setTeam(TeamSnapshotPtr team) {
    team_ = std::move(team);
    update();
}

void WorldModelView::setHeatMap(std::optional<Leg> leg) {
    heatMap_ = leg;
    update();
}

int WorldModelView::heightForWidth(int w) const {
    if (!team_ || team_->maze.cols() <= 0) return w * 3 / 4 + kTitleHeight;
    return w * team_->maze.rows() / team_->maze.cols() + kTitleHeight + 8;
}

QTransform WorldModelView::groundToWidget() const {
    if (!team_) return {};
    return ArenaPainter::fitTopDown(team_->maze, QRectF(rect()).adjusted(0, kTitleHeight, 0, 0), 6);
}

void WorldModelView::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.fillRect(rect(), palette().window());
    const QColor colour = robotColour(robot_);
    p.fillRect(QRect(0, 0, 5, kTitleHeight), colour);
    QFont bold = font();
    bold.setBold(true);
    p.setFont(bold);
    p.setPen(palette().windowText().color());
    const RobotSnapshot* robot = nullptr;
    if (team_)
        for (const RobotSnapshot& r : team_->robots)
            if (r.id == robot_) robot = &r;
    QString title = width() < 240 ? tr("Robot %1").arg(robot_)
                                  : tr("Robot %1 (%2)").arg(robot_).arg(robotColourName(robot_));
    if (robot)
        title += tr("  ·  trial %1, %2 leg%3")
                     .arg(robot->trial)
                     .arg(QString::fromLatin1(legName(robot->leg)))
                     .arg(robot->finished ? tr(", done") : QString());
    const QRect titleRect(10, 0, width() - 12, kTitleHeight);
    p.drawText(titleRect, Qt::AlignVCenter | Qt::AlignLeft,
               p.fontMetrics().elidedText(title, Qt::ElideRight, titleRect.width()));
    setToolTip(title);
    if (!team_ || !robot) {
        p.setFont(font());
        p.drawText(rect().adjusted(0, kTitleHeight, 0, 0), Qt::AlignCenter, tr("no run yet"));
        return;
    }
    ArenaScene scene;
    scene.maze = &team_->maze;
    scene.team = team_.get();
    scene.focusRobots = {robot_};
    scene.layers = ArenaLayer::Grid | ArenaLayer::Knowledge | ArenaLayer::GoalAndHomes |
                   ArenaLayer::PolicyArrows | ArenaLayer::Robots | ArenaLayer::Targets;
    if (heatMap_) {
        scene.layers |= ArenaLayer::EvaluationHeatMap;
        scene.heatMapLeg = *heatMap_;
    }
    ArenaPainter::paint(p, groundToWidget(), scene);
}

} // namespace coopdyna
