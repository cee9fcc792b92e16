// The interface of a rig the station runs trials on (the hardware rig, the simulated rig): start
// and stop a supervised trial, E-STOP, the calibration, and what the rig reports (camera, radio,
// legs, pauses), declared once for every rig.
#pragma once

#include "experiment/GridExecutor.h"
#include "rig/RigTrialRunner.h"
#include "rig/RigTrialSupervisor.h"
#include "vision/CameraGroundMap.h"
#include "vision/FrameSource.h"

#include <QList>
#include <QObject>
#include <QString>
#include <functional>
#include <memory>
#include <optional>

namespace coopdyna::rig {

// What the owner (the UI thread) calls; each call returns at once. The trial's supervisor runs on
// the rig's own thread; `RigTrialRunnerSettings::onCycle` sees it there after every control cycle.
class Rig : public QObject {
    Q_OBJECT
public:
    using QObject::QObject;
    ~Rig() override;

    // A trial of `supervisor` with poses through `calibration` (raw pixels -> floor). Returns what
    // is wrong (fewer markers than robots, a bad tracker setup) or empty. A trial still running is
    // stopped first.
    virtual QString startTrial(std::unique_ptr<RigTrialSupervisor> supervisor,
                               const CameraGroundMap& calibration,
                               RigTrialRunnerSettings runner = {}) = 0;
    // Before Start (issue 27): the robots of `supervisor` as the rig sees them, through
    // `calibration`; the supervisor only shows (no decisions, no commands), `observer.onCycle`
    // sees it on the rig's thread with the poses tracked now, every robot at stop, a few times a
    // second. The rig's devices (tracking, the radio link) are those the next trial uses. Returns
    // what is wrong (a trial runs, fewer markers than robots), or empty; a rig with nothing to
    // show shows nothing.
    virtual QString show(std::unique_ptr<RigTrialSupervisor> supervisor,
                         const CameraGroundMap& calibration, RigTrialRunnerSettings observer) {
        (void)supervisor;
        (void)calibration;
        (void)observer;
        return {};
    }
    // Never waits: the trial's signals stop at once and every robot gets stop; then `last`
    // (optional) sees the supervisor once more on the trial's thread (e.g. a checkpoint). Every
    // leg that ended before `last` still arrives (legEnded), ahead of what `last` posts.
    virtual void stopTrial(std::function<void(const RigTrialSupervisor&)> last = {}) = 0;
    virtual bool trialRunning() const = 0;
    // Blocks until the last stopped trial's `last` has run on the trial's thread (shutdown: what
    // it queued to the owner, legs first, can then be delivered before the rig goes).
    virtual void waitForStop() {}
    // Stop frames to every robot at once (within one radio frame) and the trial pauses; queued.
    virtual void setEmergencyStop(bool engaged) = 0;
    // `f` with the running trial's supervisor on the trial's thread (queued; not run without a
    // trial): what the owner asks of the team in place (issue 27: accepting tracked cells).
    virtual void withSupervisor(std::function<void(RigTrialSupervisor&)> f) { (void)f; }
    // The tracker of the shown or running trial and of the next ones.
    virtual void setCalibration(const CameraGroundMap& calibration) = 0;
    // The owner has shown the last displayFrame(): the next may come.
    virtual void displayFrameTaken() = 0;
    // The radio reaches the robots (any thread: the trial's observer asks it every cycle).
    virtual bool linkUp() const = 0;
    // One line for the session log: which rig, which devices.
    virtual QString describe() const = 0;

    // What only some rigs can do. A real robot cannot be frozen mid-drive: the hardware rig has no
    // pause (the session stops instead).
    virtual bool canPause() const { return false; }
    // Its trials reach their supervisor (withSupervisor) and report every control cycle, so a Stop
    // can end the run once the drives under way have arrived (RigTrialSupervisor::
    // setHoldBeforeDecision); false: Stop ends it at once.
    virtual bool stopsAtStepEnd() const { return false; }
    // Frozen (the world waits with the trial) or going on; `then` as stopTrial's `last`.
    virtual void setPaused(bool paused, std::function<void(const RigTrialSupervisor&)> then = {}) {
        (void)paused;
        (void)then;
    }
    // True if the rig itself puts every robot where the supervisor believes it (the simulated
    // rig); else a resumed trial waits until the operator has placed them (docs/rig.md).
    virtual bool placesRobots() const { return false; }
    // The camera's own calibration for `maze` when the rig has one (the simulated camera), so that
    // no operator calibration is needed.
    virtual std::optional<CameraGroundMap> ownCalibration(const Maze& maze) const {
        (void)maze;
        return std::nullopt;
    }
    // Rig seconds per wall second (the simulated rig; a real rig runs in real time).
    virtual void setTimeScale(double timeScale) { (void)timeScale; }

signals:
    // A copy of the newest frame for display (BGR cv::Mat in a VideoFrame) and the tracker's time
    // for it (ms; 0 when no trial tracks).
    void displayFrame(const coopdyna::VideoFrame& frame, double trackingMs);
    // Per robot, the fresh poses per second, over windows of at least half a second.
    void posesPerSecond(const QList<double>& rates);
    void cameraFps(double fps);
    void cameraError(const QString& message); // once per cause and connection
    void cameraEnded();
    void radioError(const QString& message); // the port's own words ("radio: cannot open ...")
    void radioConnected();
    // The running trial.
    void legEnded(const coopdyna::LegRecord& leg);
    void pauseChanged(coopdyna::rig::PauseCause cause);
    void pauseReported(const QString& reason);
    void finished();
    // A trial that startTrial() took could not start after all (what the rig's own thread found
    // wrong): no trial runs.
    void trialRefused(const QString& message);
};

} // namespace coopdyna::rig
