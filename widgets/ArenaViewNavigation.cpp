// ArenaView's navigation: zoom, follow a robot, and the small toolbar and menu the view owns
// (issue 27: on a 64x64 maze robots were 5 px dots).
#include "ArenaView.h"

#include <QActionGroup>
#include <QContextMenuEvent>
#include <QKeyEvent>
#include <QLineF>
#include <QMenu>
#include <QToolBar>
#include <QToolButton>
#include <QWheelEvent>
#include <QWidgetAction>
#include <algorithm>
#include <cmath>

namespace coopdyna {

void ArenaView::buildViewBar() {
    bar_ = new QToolBar(this);
    bar_->setObjectName(QStringLiteral("arena-view-bar"));
    bar_->setToolButtonStyle(Qt::ToolButtonTextOnly);
    bar_->setAutoFillBackground(true);
    auto* out = new QAction(QStringLiteral("\u2212"), this);
    out->setObjectName(QStringLiteral("arena-zoom-out"));
    out->setToolTip(tr("Zoom out (-)"));
    connect(out, &QAction::triggered, this, [this] { zoomBy(1 / 1.25); });
    auto* in = new QAction(QStringLiteral("+"), this);
    in->setObjectName(QStringLiteral("arena-zoom-in"));
    in->setToolTip(tr("Zoom in (+; the wheel zooms about the cursor)"));
    connect(in, &QAction::triggered, this, [this] { zoomBy(1.25); });
    auto* fit = new QAction(tr("Fit"), this);
    fit->setObjectName(QStringLiteral("arena-fit"));
    fit->setToolTip(tr("The whole arena in the view; stops following (Ctrl+0)"));
    connect(fit, &QAction::triggered, this, &ArenaView::resetZoom);
    bar_->addAction(out);
    bar_->addAction(in);
    bar_->addAction(fit);
    followButton_ = new QToolButton;
    followButton_->setObjectName(QStringLiteral("arena-follow"));
    followButton_->setText(tr("Follow"));
    followButton_->setToolTip(tr("Keep a robot at the centre of the view, zoomed in to read it"));
    followButton_->setPopupMode(QToolButton::InstantPopup);
    auto* followMenu = new QMenu(followButton_);
    connect(followMenu, &QMenu::aboutToShow, this,
            [this, followMenu] { fillFollowMenu(followMenu); });
    followButton_->setMenu(followMenu);
    bar_->addWidget(followButton_);
    bar_->adjustSize();
}

// Who can be followed: the running team's robots, or before a run the robots of the planned homes.
void ArenaView::fillFollowMenu(QMenu* menu) {
    menu->clear();
    qDeleteAll(menu->findChildren<QActionGroup*>(Qt::FindDirectChildrenOnly));
    auto* group = new QActionGroup(menu);
    QAction* nobody = menu->addAction(tr("Nobody"));
    nobody->setCheckable(true);
    nobody->setChecked(!follow_);
    group->addAction(nobody);
    connect(nobody, &QAction::triggered, this, [this] { setFollowRobot(std::nullopt); });
    std::vector<int> ids;
    if (team_ && !team_->robots.empty())
        for (const RobotSnapshot& r : team_->robots)
            ids.push_back(r.id);
    else
        for (std::size_t i = 0; i < plannedHomes_.size(); ++i)
            ids.push_back(static_cast<int>(i) + 1);
    for (int id : ids) {
        QAction* a = menu->addAction(tr("Robot %1").arg(id));
        a->setObjectName(QStringLiteral("follow-robot-%1").arg(id));
        a->setCheckable(true);
        a->setChecked(follow_ == id);
        group->addAction(a);
        connect(a, &QAction::triggered, this, [this, id] { setFollowRobot(id); });
    }
}

QMenu* ArenaView::viewMenu() {
    if (!viewMenu_) {
        viewMenu_ = new QMenu(this);
        for (QAction* a : bar_->actions())
            if (!qobject_cast<QWidgetAction*>(a)) viewMenu_->addAction(a);
        QMenu* follow = viewMenu_->addMenu(tr("Follow"));
        connect(follow, &QMenu::aboutToShow, this, [this, follow] { fillFollowMenu(follow); });
    }
    return viewMenu_;
}

void ArenaView::zoomBy(double factor) {
    const double newZoom = std::clamp(zoom_ * factor, kMinZoom, kMaxZoom);
    // About the centre: the ground point drawn there stays there.
    pan_ *= newZoom / zoom_;
    zoom_ = newZoom;
    update();
}

void ArenaView::setFollowRobot(std::optional<int> robot) {
    if (!robot) {
        stopFollowing();
        return;
    }
    follow_ = robot;
    // A readable zoom: the followed robot's cell at least kFollowCellPx wide.
    const std::optional<QPointF> g = followedGround();
    const std::optional<QPointF> at = followedBase();
    if (g && at && maze_.cellSide() > 0) {
        const GroundToDevice base = cameraMode() ? GroundToDevice(*groundMap_, frameFit())
                                                 : GroundToDevice(baseTransform());
        const double side = maze_.cellSide();
        const double px = std::sqrt(QLineF(*at, base.map(*g + QPointF(side, 0))).length() *
                                    QLineF(*at, base.map(*g + QPointF(0, side))).length());
        if (px > 1e-6) zoom_ = std::clamp(std::max(zoom_, kFollowCellPx / px), kMinZoom, kMaxZoom);
    }
    followButton_->setText(tr("Following %1").arg(*robot));
    bar_->adjustSize();
    bar_->move(width() - bar_->width() - 6, 6);
    update();
}

void ArenaView::stopFollowing() {
    if (!follow_) return;
    pan_ = effectivePan(); // the view stays where following left it
    follow_.reset();
    followButton_->setText(tr("Follow"));
    bar_->adjustSize();
    bar_->move(width() - bar_->width() - 6, 6);
    update();
}

std::optional<QPointF> ArenaView::followedGround() const {
    if (!follow_ || maze_.cellSide() <= 0) return std::nullopt;
    const double side = maze_.cellSide();
    const auto centreOf = [side](Cell c) {
        return QPointF((c.col + 0.5) * side, (c.row + 0.5) * side);
    };
    if (team_ && !team_->robots.empty()) {
        for (const RobotSnapshot& r : team_->robots)
            if (r.id == *follow_)
                return r.groundPose ? QPointF(r.groundPose->x, r.groundPose->y)
                                    : centreOf(r.position);
        return std::nullopt;
    }
    const auto i = static_cast<std::size_t>(*follow_ - 1);
    if (*follow_ >= 1 && i < plannedHomes_.size()) return centreOf(plannedHomes_[i]);
    return std::nullopt;
}

std::optional<QPointF> ArenaView::followedBase() const {
    const std::optional<QPointF> g = followedGround();
    if (!g) return std::nullopt;
    if (cameraMode()) return GroundToDevice(*groundMap_, frameFit()).map(*g);
    return baseTransform().map(*g);
}

QPointF ArenaView::effectivePan() const {
    // widget = c + pan + zoom * (base - c): the followed robot's base point lands on c.
    if (const std::optional<QPointF> at = followedBase())
        return -zoom_ * (*at - QPointF(width() / 2.0, height() / 2.0));
    return pan_;
}

void ArenaView::resetZoom() {
    stopFollowing();
    zoom_ = 1.0;
    pan_ = {};
    update();
}

void ArenaView::wheelEvent(QWheelEvent* event) {
    const double factor = std::pow(1.0015, event->angleDelta().y());
    if (follow_) { // the followed robot stays at the centre
        zoomBy(factor);
        return;
    }
    // Zoom about the cursor: the ground point under it stays put.
    const double newZoom = std::clamp(zoom_ * factor, kMinZoom, kMaxZoom);
    const QPointF c(width() / 2.0, height() / 2.0);
    const QPointF cursor = event->position();
    // widget = c + pan + zoom * (base - c): keep `cursor` fixed.
    const QPointF base = (cursor - c - pan_) / zoom_ + c;
    zoom_ = newZoom;
    pan_ = cursor - c - zoom_ * (base - c);
    update();
}

void ArenaView::keyPressEvent(QKeyEvent* event) {
    switch (event->key()) {
    case Qt::Key_Plus:
    case Qt::Key_Equal: // + without Shift on most layouts
        zoomBy(1.25);
        return;
    case Qt::Key_Minus:
        zoomBy(1 / 1.25);
        return;
    default:
        QWidget::keyPressEvent(event);
    }
}

void ArenaView::contextMenuEvent(QContextMenuEvent* event) {
    // The right button erases with the obstacle tools, and clicks corners while calibrating.
    event->accept();
    if (calibration_ || tool_ == MazeTool::Obstacle || tool_ == MazeTool::Erase) return;
    viewMenu()->popup(event->globalPos());
}

void ArenaView::resizeEvent(QResizeEvent*) {
    bar_->move(width() - bar_->width() - 6, 6);
}

} // namespace coopdyna
