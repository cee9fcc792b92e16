#include "WorldModelView.h"

#include "ArenaPainter.h"
#include "RobotColours.h"

#include <QFontMetrics>
#include <QMouseEvent>
#include <QPainter>

namespace coopdyna {

namespace {
constexpr int kTitleHeight = 36; // two lines
}

WorldModelView::WorldModelView(int robot, QWidget* parent) : QWidget(parent), robot_(robot) {
    setMinimumSize(110, 110);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Preferred);
}

void WorldModelView::setTeam(TeamSnapshotPtr team) {
    team_ = std::move(team);
    setToolTip(headerText() + tr("\nDouble-click to see it large"));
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

const RobotSnapshot* WorldModelView::robotSnapshot() const {
    if (team_)
        for (const RobotSnapshot& r : team_->robots)
            if (r.id == robot_) return &r;
    return nullptr;
}

QString WorldModelView::headerText() const {
    QString text = tr("Robot %1 (%2)").arg(robot_).arg(robotColourName(robot_));
    if (const RobotSnapshot* r = robotSnapshot())
        text += tr(": trial %1, %2 leg%3")
                    .arg(r->trial)
                    .arg(QString::fromLatin1(legName(r->leg)))
                    .arg(r->finished ? tr(", done") : QString());
    return text;
}

QStringList WorldModelView::headerLines() const {
    QFont bold = font();
    bold.setBold(true);
    const int w = width() - 12;
    // The colour's name only where it fits: the bar beside the header shows the colour.
    const QString full = tr("Robot %1 (%2)").arg(robot_).arg(robotColourName(robot_));
    const QFontMetrics boldMetrics(bold);
    QString first = boldMetrics.horizontalAdvance(full) <= w ? full : tr("Robot %1").arg(robot_);
    first = boldMetrics.elidedText(first, Qt::ElideRight, w);
    QString second;
    if (const RobotSnapshot* r = robotSnapshot()) {
        const QFontMetrics metrics(font());
        // Done, its leg no longer matters.
        second =
            r->finished
                ? tr("trial %1, done").arg(r->trial)
                : tr("trial %1, %2 leg").arg(r->trial).arg(QString::fromLatin1(legName(r->leg)));
        if (!r->finished && metrics.horizontalAdvance(second) > w) // "trial 5, forward"
            second = tr("trial %1, %2").arg(r->trial).arg(QString::fromLatin1(legName(r->leg)));
        second = metrics.elidedText(second, Qt::ElideRight, w);
    }
    return {first, second};
}

void WorldModelView::mouseDoubleClickEvent(QMouseEvent* event) {
    if (event->button() == Qt::LeftButton) emit enlargeRequested(robot_);
}

void WorldModelView::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.fillRect(rect(), palette().window());
    const QColor colour = robotColour(robot_);
    p.fillRect(QRect(0, 0, 5, kTitleHeight - 2), colour);
    const QStringList lines = headerLines();
    QFont bold = font();
    bold.setBold(true);
    p.setFont(bold);
    p.setPen(palette().windowText().color());
    p.drawText(QRect(10, 0, width() - 12, kTitleHeight / 2), Qt::AlignVCenter | Qt::AlignLeft,
               lines.value(0));
    p.setFont(font());
    p.drawText(QRect(10, kTitleHeight / 2, width() - 12, kTitleHeight / 2),
               Qt::AlignVCenter | Qt::AlignLeft, lines.value(1));
    if (!team_ || !robotSnapshot()) {
        p.drawText(rect().adjusted(0, kTitleHeight, 0, 0), Qt::AlignCenter, tr("no run yet"));
        return;
    }
    ArenaScene scene;
    scene.maze = &team_->maze;
    scene.team = team_.get();
    scene.focusRobots = {robot_};
    scene.layers = ArenaLayer::Grid | ArenaLayer::Knowledge | ArenaLayer::GoalAndHomes |
                   ArenaLayer::PolicyArrows | ArenaLayer::Robots | ArenaLayer::Targets;
    scene.minRobotRadiusPx = kMinRobotRadiusPx;
    scene.minMarkerPx = kMinMarkerPx;
    if (heatMap_) {
        scene.layers |= ArenaLayer::EvaluationHeatMap;
        scene.heatMapLeg = *heatMap_;
    }
    ArenaPainter::paint(p, groundToWidget(), scene);
}

} // namespace coopdyna
