// The main window's status bar: the run's state and why (RunCause.h), and the rates, each measured
// in wall time from what actually arrives (none when nothing does), rig time beside them when the
// simulated rig's time scale is not 1; every field has a fixed width so that nothing jumps.
#pragma once

#include "RunCauseText.h"
#include "TeamSnapshot.h"

#include <QElapsedTimer>
#include <QObject>
#include <deque>

class QLabel;
class QStatusBar;
class QTimer;

namespace coopdyna {

// Events per wall second over the last second: nullopt when fewer than two arrived in it.
class WallRateMeter {
public:
    void arrived(qint64 nowMs);
    std::optional<double> rate(qint64 nowMs) const;
    void clear() { times_.clear(); }

private:
    std::deque<qint64> times_;
};

class StatusFields : public QObject {
    Q_OBJECT
public:
    explicit StatusFields(QStatusBar* bar);

    void setState(const RunStateText& state);
    // What runs the trials: "grid executor", "simulated rig", "hardware rig: camera …, radio …".
    void setRunner(bool rig, const QString& text, const QString& details = {});
    void showSnapshot(const TeamSnapshot& snapshot);
    // A camera frame reached the window (the rate shown is of frames shown, not rendered).
    void frameArrived();
    void setCameraTip(const QString& tip);
    void setCell(const QString& text);
    // The run's progress, "trial 3 of 5" (empty: none).
    void setProgress(const QString& text);

    // For tests: the fields' texts.
    QString stateText() const;
    QString progressText() const;
    QString cameraText() const;
    QString rateText() const;     // "7.4 ticks/s", "0.40 decisions/s"
    QString planningText() const; // "1.2k planning steps/s"
    QString controlText() const;
    QString rigTimeText() const;
    QString runnerText() const;
    bool rigTimeVisible() const;

private:
    void refreshRates();

    QLabel* state_;
    QLabel* progress_;
    QLabel* tick_;
    QLabel* rate_;
    QLabel* planning_;
    QLabel* camera_;
    QLabel* tracking_;
    QLabel* control_;
    QLabel* rigTime_;
    QLabel* runner_;
    QLabel* cell_;
    QTimer* timer_;
    QElapsedTimer clock_;
    WallRateMeter frames_;
    bool rig_ = false;
    qint64 lastSnapshotMs_ = -100000;
    TeamSnapshot last_; // the rates of the newest snapshot (no tables)
};

} // namespace coopdyna
