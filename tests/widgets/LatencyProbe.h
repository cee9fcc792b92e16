// An event-loop latency probe for GUI tests: a 5 ms timer on the UI thread measuring its own
// lateness, i.e. the longest time the event loop was blocked.
#pragma once

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>

#include <algorithm>

class LatencyProbe : public QObject {
public:
    LatencyProbe() {
        timer_.setTimerType(Qt::PreciseTimer);
        timer_.setInterval(kPeriodMs);
        connect(&timer_, &QTimer::timeout, this, [this] {
            const qint64 now = clock_.elapsed();
            worst_ = std::max(worst_, now - last_ - kPeriodMs);
            last_ = now;
        });
        clock_.start();
        timer_.start();
    }
    qint64 worstLatenessMs() const { return worst_; }
    void reset() {
        worst_ = 0;
        last_ = clock_.elapsed();
    }

private:
    static constexpr qint64 kPeriodMs = 5;
    QTimer timer_;
    QElapsedTimer clock_;
    qint64 last_ = 0;
    qint64 worst_ = 0;
};
