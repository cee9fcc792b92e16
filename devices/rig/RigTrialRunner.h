// Trials on a real (or pty-simulated) rig: the supervisor on the engine thread, poses in, radio
// out.
#pragma once

#include "experiment/GridExecutor.h"
#include "rig/RigTrialSupervisor.h"

#include <QElapsedTimer>
#include <QObject>
#include <QThread>
#include <QTimer>
#include <functional>
#include <memory>
#include <string>

namespace coopdyna::radio {
class RadioLink;
}

namespace coopdyna::rig {

class PoseSource;

struct RigTrialRunnerSettings {
    double controlRate = 20.0; // control cycles per wall second
    // Optional: called on the engine thread after every control cycle with the supervisor, the
    // poses it used and the commands it sent (e.g. for the app's snapshots; must not block).
    std::function<void(const RigTrialSupervisor&, const std::vector<std::optional<GroundPose>>&,
                       const std::vector<DriveCommand>&)>
        onCycle;
    // False: the trial is only shown (the hardware rig before Start, issue 27): each cycle reads
    // the poses and calls onCycle with stop commands; no decision is made, nothing is sent to the
    // link, and stopping sends nothing either (the link may carry the next trial's commands).
    bool decide = true;
};

// Lives on the engine thread: a timer runs a control cycle, reading poses (thread-safe source) and
// queueing the commands to the radio link (its calls are queued to the radio thread).
class RigTrialWorker : public QObject {
    Q_OBJECT
public:
    RigTrialWorker(std::unique_ptr<RigTrialSupervisor> supervisor, PoseSource& poses,
                   radio::RadioLink& link, RigTrialRunnerSettings settings);
    ~RigTrialWorker() override;
    void start();
    void stop(); // stops all robots and the timer
    void setEmergencyStop(bool engaged);
    void withSupervisor(const std::function<void(RigTrialSupervisor&)>& f) { f(*supervisor_); }
    // The operator's pause (RigTrialSupervisor::setOperatorPause), then `then` on this thread.
    void setOperatorPause(bool paused, const std::function<void(const RigTrialSupervisor&)>& then);
    const RigTrialSupervisor& supervisor() const { return *supervisor_; }

signals:
    void legEnded(const coopdyna::LegRecord& leg);
    void pauseChanged(coopdyna::rig::PauseCause cause);
    // With each pause change: the cause for the operator, naming lost robots (1-based).
    void pauseReported(const QString& reason);
    void finished();

private:
    void cycle();

    std::unique_ptr<RigTrialSupervisor> supervisor_;
    PoseSource& poses_;
    radio::RadioLink& link_;
    RigTrialRunnerSettings settings_;
    std::unique_ptr<QTimer> timer_;
    QElapsedTimer clock_;
    // The operator's text for a pause: the supervisor's reason, and for lost robots the camera's
    // fault when there is one.
    std::string pauseText(PauseCause cause) const;
    void reportPause(std::string text); // logs it, keeps it as the last reported, emits it
    std::string lastReported_;          // the pause text last reported
};

// The facade: owns the engine thread and the worker; every signal arrives queued on the owner's
// thread.
class RigTrialRunner : public QObject {
    Q_OBJECT
public:
    // `poses` and `link` must outlive the runner.
    RigTrialRunner(std::unique_ptr<RigTrialSupervisor> supervisor, PoseSource& poses,
                   radio::RadioLink& link, RigTrialRunnerSettings settings = {},
                   QObject* parent = nullptr);
    ~RigTrialRunner() override; // stops the robots and waits for the engine thread

    void start();
    // Stops every robot at once on the radio (stop frames) and pauses the trial until released.
    void setEmergencyStop(bool engaged);
    // Queued: holds every robot where it stands (stop frames) until released; `then` (optional)
    // sees the supervisor on the engine thread right after (e.g. for a checkpoint).
    void setOperatorPause(bool paused, std::function<void(const RigTrialSupervisor&)> then = {});
    // Queued: `f` with the supervisor on the engine thread.
    void withSupervisor(std::function<void(RigTrialSupervisor&)> f);
    // Queued: every robot gets stop and the cycles end, then `then` (optional) sees the supervisor
    // on the engine thread (e.g. for a last checkpoint).
    void stopThen(std::function<void(const RigTrialSupervisor&)> then);
    // The trial's legs straight from the engine thread to `receiver`'s thread (queued), not
    // through this runner: they still arrive when the runner is ended on another thread (its
    // queued events go with it), and ahead of what stopThen's `then` posts after them.
    template <typename F> void forwardLegs(QObject* receiver, F f) {
        connect(worker_, &RigTrialWorker::legEnded, receiver, std::move(f), Qt::QueuedConnection);
    }

signals:
    void legEnded(const coopdyna::LegRecord& leg);
    void pauseChanged(coopdyna::rig::PauseCause cause);
    // With each pause change: the cause for the operator, naming lost robots (1-based).
    void pauseReported(const QString& reason);
    void finished();

private:
    QThread thread_;
    RigTrialWorker* worker_; // deleted on its thread when the thread finishes
};

} // namespace coopdyna::rig
