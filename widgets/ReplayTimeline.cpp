#include "ReplayTimeline.h"

#include <QHelpEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QStyle>
#include <QStyleOptionSlider>
#include <QToolTip>
#include <algorithm>
#include <cstdlib>

namespace coopdyna {

namespace {

constexpr int kLaneHeight = 12; // each lane's band of pixels
constexpr int kNear = 4;        // a mark within this many pixels is under the mouse
constexpr int kTipLines = 8;    // marks listed in one tooltip at most

} // namespace

ReplayTimeline::ReplayTimeline(QWidget* parent) : QSlider(Qt::Horizontal, parent) {
    setMouseTracking(true);
    setPageStep(10);
}

QSize ReplayTimeline::sizeHint() const {
    const QSize s = QSlider::sizeHint();
    return {s.width(), s.height() + 2 * kLaneHeight + 4};
}

QSize ReplayTimeline::minimumSizeHint() const {
    const QSize s = QSlider::minimumSizeHint();
    return {s.width(), s.height() + 2 * kLaneHeight + 4};
}

void ReplayTimeline::setMarks(std::vector<TimelineMark> marks) {
    marks_ = std::move(marks);
    update();
}

// As QSlider maps a value to the handle's position: the groove less the handle's length.
ReplayTimeline::Geometry ReplayTimeline::geometry() const {
    QStyleOptionSlider opt;
    initStyleOption(&opt);
    const QRect groove =
        style()->subControlRect(QStyle::CC_Slider, &opt, QStyle::SC_SliderGroove, this);
    const QRect handle =
        style()->subControlRect(QStyle::CC_Slider, &opt, QStyle::SC_SliderHandle, this);
    return {groove.x() + handle.width() / 2, groove.width() - handle.width(), opt.upsideDown};
}

int ReplayTimeline::xOf(const Geometry& g, long value) const {
    return g.origin + QStyle::sliderPositionFromValue(minimum(), maximum(), static_cast<int>(value),
                                                      g.span, g.upsideDown);
}

int ReplayTimeline::xForValue(long value) const {
    return xOf(geometry(), value);
}

long ReplayTimeline::valueForX(int x) const {
    const Geometry g = geometry();
    return QStyle::sliderValueFromPosition(minimum(), maximum(), x - g.origin, g.span,
                                           g.upsideDown);
}

int ReplayTimeline::laneY(int lane) const {
    if (lane == 0) return 2 + kLaneHeight / 2;
    if (lane == 1) return height() - 2 - kLaneHeight / 2;
    return height() / 2;
}

int ReplayTimeline::laneAt(int y) const {
    if (y < 2 + kLaneHeight) return 0;
    if (y >= height() - 2 - kLaneHeight) return 1;
    return -1;
}

std::vector<const TimelineMark*> ReplayTimeline::marksNear(QPoint pos) const {
    std::vector<const TimelineMark*> near;
    const int lane = laneAt(pos.y());
    if (lane < 0) return near;
    const Geometry g = geometry();
    for (const TimelineMark& m : marks_)
        if (m.lane == lane && std::abs(xOf(g, m.value) - pos.x()) <= kNear) near.push_back(&m);
    std::stable_sort(near.begin(), near.end(), [&](const TimelineMark* a, const TimelineMark* b) {
        return std::abs(xOf(g, a->value) - pos.x()) < std::abs(xOf(g, b->value) - pos.x());
    });
    return near;
}

const TimelineMark* ReplayTimeline::markAt(QPoint pos) const {
    const std::vector<const TimelineMark*> near = marksNear(pos);
    return near.empty() ? nullptr : near.front();
}

QString ReplayTimeline::toolTipAt(QPoint pos) const {
    const std::vector<const TimelineMark*> near = marksNear(pos);
    if (near.empty()) return tr("decision %1").arg(valueForX(pos.x()));
    QStringList lines;
    for (std::size_t i = 0; i < near.size() && i < static_cast<std::size_t>(kTipLines); ++i)
        lines << tr("decision %1: %2").arg(near[i]->value).arg(near[i]->text);
    if (near.size() > static_cast<std::size_t>(kTipLines))
        lines << tr("… and %1 more").arg(near.size() - kTipLines);
    return lines.join(QLatin1Char('\n'));
}

bool ReplayTimeline::event(QEvent* e) {
    if (e->type() == QEvent::ToolTip) {
        const auto* help = static_cast<QHelpEvent*>(e);
        QToolTip::showText(help->globalPos(), toolTipAt(help->pos()), this);
        return true;
    }
    return QSlider::event(e);
}

void ReplayTimeline::paintEvent(QPaintEvent* e) {
    QSlider::paintEvent(e);
    QPainter p(this);
    const Geometry g = geometry();
    for (const TimelineMark& m : marks_) {
        const int x = xOf(g, m.value);
        const int y = laneY(m.lane);
        // Events above stand taller than the robots' many leg ends below.
        const int half = m.lane == 0 ? kLaneHeight / 2 : kLaneHeight / 3;
        p.setPen(QPen(m.colour, m.lane == 0 ? 2 : 1));
        p.drawLine(x, y - half, x, y + half);
    }
}

// A click on a mark jumps to it; one elsewhere on the timeline jumps to the decision there (and,
// on the handle, drags it as a slider does) instead of paging.
void ReplayTimeline::mousePressEvent(QMouseEvent* e) {
    if (e->button() != Qt::LeftButton || maximum() <= minimum()) return QSlider::mousePressEvent(e);
    const QPoint pos = e->position().toPoint();
    if (const TimelineMark* m = markAt(pos)) {
        const long v = m->value;
        setValue(static_cast<int>(v));
        emit markClicked(v);
        e->accept();
        return;
    }
    QStyleOptionSlider opt;
    initStyleOption(&opt);
    QRect handle = style()->subControlRect(QStyle::CC_Slider, &opt, QStyle::SC_SliderHandle, this);
    if (!handle.contains(pos)) {
        setValue(static_cast<int>(valueForX(pos.x())));
        initStyleOption(&opt);
        handle = style()->subControlRect(QStyle::CC_Slider, &opt, QStyle::SC_SliderHandle, this);
        if (!handle.contains(pos)) { // a lane: no drag to begin
            e->accept();
            return;
        }
    }
    QSlider::mousePressEvent(e);
}

} // namespace coopdyna
