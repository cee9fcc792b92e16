// The replay window's timeline: a slider over a run's decisions with marks painted in two lanes
// (events above the groove, robots' leg ends and deadlocks below), a tooltip saying what the marks
// under the mouse are, a click on a mark jumping to it and a click on the groove jumping there.
#pragma once

#include <QColor>
#include <QSlider>
#include <QString>
#include <optional>
#include <vector>

namespace coopdyna {

struct TimelineMark {
    long value = 0; // the slider value (decision) it stands at
    int lane = 0;   // 0 above the groove, 1 below
    QColor colour;
    QString text;
};

class ReplayTimeline : public QSlider {
    Q_OBJECT
public:
    explicit ReplayTimeline(QWidget* parent = nullptr);

    void setMarks(std::vector<TimelineMark> marks);
    const std::vector<TimelineMark>& marks() const { return marks_; }

    // The x (widget pixels) of a value's centre, and the value of an x, as the slider maps them.
    int xForValue(long value) const;
    long valueForX(int x) const;
    // The vertical centre of a lane, or of the groove (lane -1).
    int laneY(int lane) const;
    // What the tooltip says at `pos` (the marks within a few pixels in its lane, else the
    // decision there).
    QString toolTipAt(QPoint pos) const;
    // The mark a click at `pos` jumps to (the nearest within a few pixels in its lane).
    const TimelineMark* markAt(QPoint pos) const;

    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

signals:
    void markClicked(long value);

protected:
    bool event(QEvent* event) override;
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;

private:
    struct Geometry {
        int origin = 0; // the x of the minimum's centre
        int span = 0;   // pixels from the minimum to the maximum
        bool upsideDown = false;
    };
    Geometry geometry() const;
    int xOf(const Geometry& g, long value) const;
    int laneAt(int y) const; // 0, 1, or -1 (the groove)
    std::vector<const TimelineMark*> marksNear(QPoint pos) const;

    std::vector<TimelineMark> marks_;
};

} // namespace coopdyna
