#include "ArenaView.h"

#include <QFontMetrics>
#include <QMouseEvent>
#include <QPainter>
#include <QToolBar>
#include <algorithm>
#include <cmath>

namespace coopdyna {

namespace {

// QTransform uses row vectors (p' = p * M); Eigen's homography column vectors (p' = H * p).
QTransform arenaQTransform(const Eigen::Matrix3d& h) {
    return QTransform(h(0, 0), h(1, 0), h(2, 0), h(0, 1), h(1, 1), h(2, 1), h(0, 2), h(1, 2),
                      h(2, 2));
}

} // namespace

ArenaView::ArenaView(QWidget* parent) : QWidget(parent) {
    setMouseTracking(true);
    setAttribute(Qt::WA_OpaquePaintEvent);
    setFocusPolicy(Qt::StrongFocus);
    setMinimumSize(240, 200);
    buildViewBar();
}

void ArenaView::setMaze(const Maze& maze) {
    const bool resized = maze.shape() != maze_.shape() || maze.cellSide() != maze_.cellSide();
    maze_ = maze;
    if (resized && !cameraMode()) resetZoom();
    update();
}

void ArenaView::setTeam(TeamSnapshotPtr team) {
    team_ = std::move(team);
    update();
}

void ArenaView::setPlannedHomes(std::vector<Cell> homes) {
    plannedHomes_ = std::move(homes);
    update();
}

void ArenaView::setFocusRobots(std::vector<int> robots) {
    focusRobots_ = std::move(robots);
    update();
}

void ArenaView::setHeatMapLeg(Leg leg) {
    heatMapLeg_ = leg;
    update();
}

void ArenaView::setLayers(ArenaLayers layers) {
    layers_ = layers;
    update();
}

void ArenaView::setLayerVisible(ArenaLayer layer, bool visible) {
    setLayers(layers_.setFlag(layer, visible));
}

void ArenaView::setEditingEnabled(bool enabled) {
    editingEnabled_ = enabled;
    if (!enabled && stroking_) {
        stroking_ = false;
        emit strokeFinished();
    }
    setCursor(enabled && tool_ != MazeTool::None ? Qt::CrossCursor : Qt::ArrowCursor);
}

void ArenaView::setCameraFrame(const QImage& frame) {
    frame_ = frame;
    update();
}

void ArenaView::setGroundMap(const CameraGroundMap& imageToGround) {
    groundMap_ = imageToGround;
    update();
}

void ArenaView::setHomography(const PlaneHomography& imageToGround) {
    setGroundMap(CameraGroundMap(imageToGround));
}

void ArenaView::clearHomography() {
    groundMap_.reset();
    update();
}

QTransform ArenaView::frameFit() const {
    QTransform fit;
    if (frame_.isNull()) return fit;
    const double scale =
        std::min(width() / double(frame_.width()), height() / double(frame_.height()));
    fit.translate((width() - scale * frame_.width()) / 2, (height() - scale * frame_.height()) / 2);
    fit.scale(scale, scale);
    return fit;
}

QTransform ArenaView::userTransform() const {
    QTransform user;
    const QPointF pan = effectivePan();
    user.translate(pan.x(), pan.y());
    user.translate(width() / 2.0, height() / 2.0);
    user.scale(zoom_, zoom_);
    user.translate(-width() / 2.0, -height() / 2.0);
    return user;
}

QTransform ArenaView::imageToWidget() const {
    return frameFit() * userTransform();
}

QTransform ArenaView::baseTransform() const {
    if (cameraMode()) {
        // Fit the camera image, then map ground -> image through the inverse of H (eq. 2).
        return arenaQTransform(groundMap_->homography().groundToImage()) * frameFit();
    }
    // Top-down, the maze keeps clear of the view's toolbar: it moves down under the bar when the
    // whole-view fit would put a corner of it there.
    const QRectF full(rect());
    const QTransform fit = ArenaPainter::fitTopDown(maze_, full);
    if (bar_->isHidden()) return fit;
    const QRectF mazeRect(0, 0, maze_.cols() * maze_.cellSide(), maze_.rows() * maze_.cellSide());
    if (!fit.mapRect(mazeRect).intersects(QRectF(bar_->geometry()))) return fit;
    return ArenaPainter::fitTopDown(maze_, full.adjusted(0, bar_->geometry().bottom() + 1, 0, 0));
}

QTransform ArenaView::groundToWidget() const {
    return baseTransform() * userTransform();
}

GroundToDevice ArenaView::groundToDevice() const {
    if (cameraMode()) return GroundToDevice(*groundMap_, imageToWidget());
    return groundToWidget();
}

void ArenaView::setCalibrationOverlay(std::optional<CalibrationOverlay> overlay) {
    calibration_ = std::move(overlay);
    bar_->setVisible(!calibration_); // the image is the operator's to click
    setCursor(calibration_ ? Qt::CrossCursor
                           : (editingEnabled_ && tool_ != MazeTool::None ? Qt::CrossCursor
                                                                         : Qt::ArrowCursor));
    update();
}

QRectF ArenaView::calibrationLabelRect(QPointF point, QSizeF size, QRectF bounds) {
    // Up and to the right of the point by default; flipped to the left or below where that side
    // would leave the view, then clamped so that a label is never cut (a point may sit on the
    // edge).
    constexpr double gap = 10, margin = 2;
    QPointF topLeft = point + QPointF(gap, -size.height() - 6);
    if (topLeft.x() + size.width() > bounds.right() - margin)
        topLeft.setX(point.x() - gap - size.width());
    if (topLeft.y() < bounds.top() + margin) topLeft.setY(point.y() + 6);
    topLeft.setX(
        std::clamp(topLeft.x(), bounds.left() + margin,
                   std::max(bounds.left() + margin, bounds.right() - margin - size.width())));
    topLeft.setY(
        std::clamp(topLeft.y(), bounds.top() + margin,
                   std::max(bounds.top() + margin, bounds.bottom() - margin - size.height())));
    return {topLeft, size};
}

void ArenaView::paintCalibration(QPainter& p) {
    const CalibrationOverlay& c = *calibration_;
    const QTransform toWidget = imageToWidget();
    if (c.candidate && maze_.cellSide() > 0) {
        // The reprojected grid through the candidate fit, in cyan: where the maze would be drawn if
        // accepted. A projective map keeps lines straight, so mapping the end points is exact.
        const QTransform g = arenaQTransform(c.candidate->groundToImage()) * toWidget;
        const double side = maze_.cellSide();
        p.save();
        p.setRenderHint(QPainter::Antialiasing);
        p.setPen(QPen(QColor(0, 229, 255, 220), 1.5));
        for (int r = 0; r <= maze_.rows(); ++r)
            p.drawLine(g.map(QPointF(0, r * side)), g.map(QPointF(maze_.cols() * side, r * side)));
        for (int col = 0; col <= maze_.cols(); ++col)
            p.drawLine(g.map(QPointF(col * side, 0)),
                       g.map(QPointF(col * side, maze_.rows() * side)));
        p.restore();
    }
    p.save();
    p.setRenderHint(QPainter::Antialiasing);
    QFont font = p.font();
    font.setPixelSize(13);
    font.setBold(true);
    p.setFont(font);
    for (std::size_t i = 0; i < c.points.size(); ++i) {
        const QPointF at = toWidget.map(c.points[i]);
        p.setPen(QPen(QColor(255, 235, 59), 2));
        p.setBrush(Qt::NoBrush);
        p.drawEllipse(at, 7, 7);
        p.drawLine(at - QPointF(11, 0), at + QPointF(11, 0));
        p.drawLine(at - QPointF(0, 11), at + QPointF(0, 11));
        QString label = QString::number(i + 1);
        if (i < c.residualsPx.size())
            label += QStringLiteral("  %1 px").arg(c.residualsPx[i], 0, 'f', 2);
        const QRectF box = calibrationLabelRect(
            at, QSizeF(p.fontMetrics().horizontalAdvance(label) + 10, 18), QRectF(rect()));
        p.setPen(Qt::NoPen);
        p.setBrush(QColor(0, 0, 0, 170));
        p.drawRoundedRect(box, 3, 3);
        p.setPen(QColor(255, 235, 59));
        p.drawText(box, Qt::AlignCenter, label);
    }
    if (c.nextHint) {
        const QPointF at = toWidget.map(*c.nextHint);
        p.setPen(QPen(QColor(0, 229, 255), 2, Qt::DashLine));
        p.setBrush(Qt::NoBrush);
        p.drawEllipse(at, 16, 16);
    }
    if (!c.prompt.isEmpty()) {
        font.setPixelSize(16);
        p.setFont(font);
        const QRectF box(
            10, 10, std::min(width() - 20.0, p.fontMetrics().horizontalAdvance(c.prompt) + 24.0),
            30);
        p.setPen(Qt::NoPen);
        p.setBrush(QColor(13, 71, 161, 220));
        p.drawRoundedRect(box, 5, 5);
        p.setPen(Qt::white);
        p.drawText(box, Qt::AlignCenter, c.prompt);
    }
    p.restore();
}

// The camera frame, smoothly scaled once per frame and size (a cached image), not on every repaint:
// snapshots repaint the view up to 30 times a second, and smooth scaling is the expensive part of
// a paint (Qt spreads it over its thread pool, which a loaded machine makes the UI thread wait
// for).
void ArenaView::setCameraLive(bool live, const QString& why) {
    if (live == cameraLive_ && why == notLiveWhy_) return;
    cameraLive_ = live;
    notLiveWhy_ = live ? QString() : why;
    update();
}

void ArenaView::paintNotLive(QPainter& p) {
    p.save();
    p.fillRect(rect(), QColor(60, 60, 60, 140));
    QFont f = font();
    f.setBold(true);
    f.setPointSizeF(f.pointSizeF() * 1.6);
    p.setFont(f);
    p.setPen(QColor(255, 220, 220));
    const QString text = notLiveWhy_.isEmpty()
                             ? tr("NOT LIVE: the camera's last frame")
                             : tr("NOT LIVE: the camera's last frame (%1)").arg(notLiveWhy_);
    p.drawText(rect().adjusted(12, 12, -12, -12),
               Qt::AlignTop | Qt::AlignHCenter | Qt::TextWordWrap, text);
    p.restore();
}

void ArenaView::paintFrame(QPainter& p) {
    const QTransform t =
        imageToWidget(); // the fit and the user's zoom and pan: scale and translation
    const QSize target(qRound(frame_.width() * t.m11()), qRound(frame_.height() * t.m22()));
    const bool cacheable =
        t.type() <= QTransform::TxScale && target.width() > 0 && target.height() > 0 &&
        qint64(target.width()) * target.height() <= 4 * qint64(width()) * height();
    if (!cacheable) {
        p.save();
        p.setRenderHint(QPainter::SmoothPixmapTransform);
        p.setTransform(t);
        p.drawImage(QPointF(0, 0), frame_);
        p.restore();
        return;
    }
    if (scaledFrameKey_ != frame_.cacheKey() || scaledFrame_.size() != target) {
        scaledFrame_ = frame_.scaled(target, Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
        scaledFrameKey_ = frame_.cacheKey();
    }
    p.drawImage(QPointF(t.dx(), t.dy()), scaledFrame_);
}

std::optional<Cell> ArenaView::cellAt(QPointF widgetPos) const {
    bool invertible = false;
    if (maze_.cellSide() <= 0) return std::nullopt;
    QPointF g;
    if (cameraMode()) {
        // Widget -> raw camera pixel -> floor (the lens undone, then H).
        const QPointF img = imageToWidget().inverted(&invertible).map(widgetPos);
        const auto ground =
            invertible ? groundMap_->toGround(Eigen::Vector2d(img.x(), img.y())) : std::nullopt;
        if (!ground) return std::nullopt;
        g = QPointF(ground->x(), ground->y());
    } else {
        const QTransform inverse = groundToWidget().inverted(&invertible);
        if (!invertible) return std::nullopt;
        g = inverse.map(widgetPos);
    }
    const Cell c{static_cast<int>(std::floor(g.y() / maze_.cellSide())),
                 static_cast<int>(std::floor(g.x() / maze_.cellSide()))};
    if (!maze_.contains(c)) return std::nullopt;
    return c;
}

void ArenaView::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.fillRect(rect(), QColor(228, 231, 236));
    if (cameraMode() || (calibration_ && !frame_.isNull())) {
        paintFrame(p);
        if (!cameraLive_) paintNotLive(p);
    }
    if (calibration_) {
        paintCalibration(p);
        return;
    }
    ArenaScene scene;
    scene.maze = &maze_;
    scene.team = team_.get();
    scene.plannedHomes = plannedHomes_;
    scene.focusRobots = focusRobots_;
    scene.heatMapLeg = heatMapLeg_;
    scene.layers = layers_;
    scene.overCamera = cameraMode();
    scene.minRobotRadiusPx = kMinRobotRadiusPx;
    scene.minMarkerPx = 12;
    ArenaPainter::paint(p, groundToDevice(), scene);
}

void ArenaView::paintAt(QPointF pos) {
    const std::optional<Cell> c = cellAt(pos);
    if (!c || (lastPainted_ && *lastPainted_ == *c)) return;
    lastPainted_ = c;
    emit cellPainted(*c, strokeObstacle_);
}

void ArenaView::mousePressEvent(QMouseEvent* event) {
    if (event->button() == Qt::MiddleButton ||
        (event->button() == Qt::LeftButton && event->modifiers() & Qt::ControlModifier)) {
        stopFollowing(); // the operator takes the view
        panFrom_ = event->position();
        setCursor(Qt::ClosedHandCursor);
        return;
    }
    if (calibration_) {
        if (event->button() == Qt::LeftButton && !frame_.isNull()) {
            bool invertible = false;
            const QTransform toImage = imageToWidget().inverted(&invertible);
            const QPointF img = toImage.map(event->position());
            if (invertible && QRectF(0, 0, frame_.width(), frame_.height()).contains(img))
                emit imagePointClicked(img);
        }
        return;
    }
    if (tool_ == MazeTool::None) return;
    if (!editingEnabled_) {
        if (event->button() == Qt::LeftButton || event->button() == Qt::RightButton)
            emit editRefused();
        return;
    }
    const std::optional<Cell> c = cellAt(event->position());
    if (!c) return;
    if (tool_ == MazeTool::Goal && event->button() == Qt::LeftButton) {
        emit goalPicked(*c);
    } else if (tool_ == MazeTool::Home && event->button() == Qt::LeftButton) {
        emit homePicked(homeRobot_, *c);
    } else if (tool_ == MazeTool::Obstacle || tool_ == MazeTool::Erase) {
        // Left paints with the tool; right always erases.
        strokeObstacle_ = tool_ == MazeTool::Obstacle && event->button() == Qt::LeftButton;
        stroking_ = true;
        lastPainted_.reset();
        emit strokeStarted();
        paintAt(event->position());
    }
}

void ArenaView::mouseMoveEvent(QMouseEvent* event) {
    if (panFrom_) {
        pan_ += event->position() - *panFrom_;
        panFrom_ = event->position();
        update();
        return;
    }
    if (stroking_) paintAt(event->position());
    emit hoveredCell(cellAt(event->position()));
}

void ArenaView::mouseReleaseEvent(QMouseEvent*) {
    if (panFrom_) {
        panFrom_.reset();
        setCursor(editingEnabled_ && tool_ != MazeTool::None ? Qt::CrossCursor : Qt::ArrowCursor);
        return;
    }
    if (stroking_) {
        stroking_ = false;
        emit strokeFinished();
    }
}

void ArenaView::leaveEvent(QEvent*) {
    emit hoveredCell(std::nullopt);
}

} // namespace coopdyna
