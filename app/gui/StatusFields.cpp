#include "StatusFields.h"

#include "StatusRateText.h"

#include <QFontMetrics>
#include <QLabel>
#include <QStatusBar>
#include <QTimer>
#include <algorithm>
#include <cmath>

namespace coopdyna {

namespace {

// A field as wide as its widest text, so that changing numbers do not move its neighbours.
QLabel* field(const QString& objectName, const QString& tip, const QString& widest) {
    auto* l = new QLabel;
    l->setObjectName(objectName);
    l->setToolTip(tip);
    l->setContentsMargins(6, 0, 6, 0);
    if (!widest.isEmpty())
        l->setMinimumWidth(QFontMetrics(l->font()).horizontalAdvance(widest) + 14);
    return l;
}

constexpr qint64 kStaleMs = 1000; // a rate with nothing behind it for this long is shown as none
const QString kNone = QStringLiteral("—");

} // namespace

void WallRateMeter::arrived(qint64 nowMs) {
    times_.push_back(nowMs);
    while (!times_.empty() && nowMs - times_.front() > kStaleMs)
        times_.pop_front();
}

std::optional<double> WallRateMeter::rate(qint64 nowMs) const {
    if (times_.size() < 2 || nowMs - times_.back() > kStaleMs) return std::nullopt;
    // Frames in the window that ends now: from the first to now, so that a stream that slows down
    // shows it before it stops.
    std::size_t n = 0;
    for (const qint64 t : times_)
        n += nowMs - t <= kStaleMs ? 1 : 0;
    if (n < 2) return std::nullopt;
    const qint64 first = times_[times_.size() - n];
    const double span = std::max<qint64>(nowMs - first, times_.back() - first);
    return span > 0 ? (n - 1) * 1000.0 / span : std::optional<double>();
}

StatusFields::StatusFields(QStatusBar* bar) : QObject(bar) {
    clock_.start();
    state_ = field(QStringLiteral("status-state"), tr("The run's state and why"), QString());
    state_->setMinimumWidth(
        QFontMetrics(state_->font()).horizontalAdvance(QStringLiteral("stopped by the operator")) +
        20);
    progress_ = field(QStringLiteral("status-progress"),
                      tr("The run's progress: the trial the slowest robot is in"),
                      QStringLiteral("all 999 trials done"));
    tick_ = field(QStringLiteral("status-tick"), tr("Run and tick (decision on the rig)"),
                  QStringLiteral("run 999 · tick 9999999"));
    rate_ = field(QStringLiteral("status-rate"), tr("Real decisions of the team per wall second"),
                  QStringLiteral("999.9 k decisions/s"));
    planning_ = field(QStringLiteral("status-planning"),
                      tr("Hypothetical Dyna steps per wall second, all robots"),
                      QStringLiteral("999.9 k planning steps/s"));
    camera_ =
        field(QStringLiteral("status-camera"), tr("Camera frames shown per wall second (rig only)"),
              QStringLiteral("camera 99.9 fps"));
    tracking_ = field(QStringLiteral("status-tracking"), tr("Tracking time per frame (rig only)"),
                      QStringLiteral("tracking 999.9 ms"));
    control_ = field(QStringLiteral("status-control"),
                     tr("Control cycles per wall second whose commands reach the robots"),
                     QStringLiteral("control 999.9 Hz"));
    rigTime_ = field(QStringLiteral("status-rig-time"),
                     tr("The simulated rig's own clock: camera frames and control cycles per rig "
                        "second (the time scale is not 1)"),
                     QStringLiteral("rig ×50: 99.9 fps, 99.9 Hz"));
    runner_ = field(QStringLiteral("status-runner"), tr("What runs the trials"), QString());
    cell_ = field(QStringLiteral("status-cell"), tr("Cell under the mouse"),
                  QStringLiteral("cell (99, 99)"));
    bar->addWidget(cell_);
    for (QLabel* l : {state_, progress_, tick_, rate_, planning_, camera_, tracking_, control_,
                      rigTime_, runner_})
        bar->addPermanentWidget(l);
    rigTime_->hide();
    setState({tr("ready"), QString(), QString()});
    timer_ = new QTimer(this);
    timer_->setInterval(250);
    connect(timer_, &QTimer::timeout, this, &StatusFields::refreshRates);
    timer_->start();
    refreshRates();
}

void StatusFields::setState(const RunStateText& state) {
    state_->setText(state.text);
    // As wide as the reason needs (the rates beside it have fixed widths and make room).
    QFont bold = state_->font();
    bold.setBold(true); // the reasons are shown in bold
    const QFontMetrics metrics(bold);
    state_->setMinimumWidth(
        std::max(metrics.horizontalAdvance(QStringLiteral("stopped by the operator")),
                 metrics.horizontalAdvance(state.text)) +
        24);
    state_->setStyleSheet(state.style);
    state_->setToolTip(state.tip.isEmpty() ? tr("The run's state") : state.tip);
}

void StatusFields::setRunner(bool rig, const QString& text, const QString& details) {
    if (rig != rig_) {
        frames_.clear();
        last_ = TeamSnapshot{};
        lastSnapshotMs_ = -100000;
    }
    rig_ = rig;
    runner_->setText(text);
    runner_->setToolTip(details.isEmpty() ? tr("What runs the trials")
                                          : tr("What runs the trials: %1").arg(details));
    refreshRates();
}

void StatusFields::showSnapshot(const TeamSnapshot& s) {
    last_.run = s.run;
    last_.tick = s.tick;
    last_.rig = s.rig;
    last_.state = s.state;
    last_.ticksPerSecond = s.ticksPerSecond;
    last_.rateWindowSeconds = s.rateWindowSeconds;
    last_.planningStepsPerSecond = s.planningStepsPerSecond;
    last_.trackingMsPerFrame = s.trackingMsPerFrame;
    last_.controlRate = s.controlRate;
    last_.timeScale = s.timeScale;
    last_.rigCameraFps = s.rigCameraFps;
    last_.rigControlRate = s.rigControlRate;
    lastSnapshotMs_ = clock_.elapsed();
    tick_->setText(s.rig ? tr("run %1 · decision %2").arg(s.run).arg(s.tick)
                         : tr("run %1 · tick %2").arg(s.run).arg(s.tick));
    refreshRates();
}

void StatusFields::frameArrived() {
    frames_.arrived(clock_.elapsed());
}

void StatusFields::setCameraTip(const QString& tip) {
    camera_->setToolTip(tip);
}

void StatusFields::setCell(const QString& text) {
    cell_->setText(text);
}

void StatusFields::refreshRates() {
    const qint64 now = clock_.elapsed();
    // Snapshots stopped coming (a run that ended, a rig that went quiet): its rates are history.
    const bool fresh = now - lastSnapshotMs_ <= kStaleMs;
    const bool running = fresh && last_.state == EngineState::Running;
    const QString unit = rig_ ? tr("decisions/s") : tr("ticks/s");
    rate_->setText(running ? statusRateText(last_.ticksPerSecond) + unit
                           : QStringLiteral("%1 %2").arg(kNone, unit));
    if (rig_ && last_.rateWindowSeconds > 0)
        rate_->setToolTip(tr("Real decisions of the team per wall second, over the last %1 s")
                              .arg(last_.rateWindowSeconds, 0, 'f', 0));
    planning_->setText(running
                           ? statusRateText(last_.planningStepsPerSecond) + tr("planning steps/s")
                           : QStringLiteral("%1 %2").arg(kNone, tr("planning steps/s")));
    if (!rig_) {
        camera_->setText(tr("camera: n/a"));
        tracking_->setText(tr("tracking: n/a"));
        control_->setText(tr("control: n/a"));
        rigTime_->hide();
        return;
    }
    const std::optional<double> fps = frames_.rate(now);
    camera_->setText(fps ? tr("camera %1 fps").arg(*fps, 0, 'f', 1) : tr("camera %1").arg(kNone));
    tracking_->setText(fps && fresh && last_.trackingMsPerFrame > 0
                           ? tr("tracking %1 ms").arg(last_.trackingMsPerFrame, 0, 'f', 1)
                           : tr("tracking %1").arg(kNone));
    control_->setText(running && last_.controlRate > 0
                          ? tr("control %1 Hz").arg(last_.controlRate, 0, 'f', 1)
                          : tr("control %1").arg(kNone));
    const bool scaled = fresh && last_.rig && std::abs(last_.timeScale - 1.0) > 1e-9;
    rigTime_->setVisible(scaled);
    if (scaled) {
        const QString rigFps = last_.rigCameraFps > 0
                                   ? QStringLiteral("%1 fps").arg(last_.rigCameraFps, 0, 'f', 1)
                                   : QStringLiteral("%1 fps").arg(kNone);
        const QString rigHz = running && last_.rigControlRate > 0
                                  ? QStringLiteral("%1 Hz").arg(last_.rigControlRate, 0, 'f', 1)
                                  : QStringLiteral("%1 Hz").arg(kNone);
        rigTime_->setText(
            tr("rig ×%1: %2, %3").arg(QString::number(last_.timeScale, 'g', 3), rigFps, rigHz));
    }
}

QString StatusFields::stateText() const {
    return state_->text();
}
QString StatusFields::cameraText() const {
    return camera_->text();
}
QString StatusFields::rateText() const {
    return rate_->text();
}
QString StatusFields::planningText() const {
    return planning_->text();
}
QString StatusFields::controlText() const {
    return control_->text();
}
QString StatusFields::rigTimeText() const {
    return rigTime_->text();
}
QString StatusFields::runnerText() const {
    return runner_->text();
}
bool StatusFields::rigTimeVisible() const {
    return !rigTime_->isHidden();
}

void StatusFields::setProgress(const QString& text) {
    progress_->setText(text);
}

QString StatusFields::progressText() const {
    return progress_->text();
}

} // namespace coopdyna
