// Trials on the in-process simulated rig for the app: the loop on the engine thread at a time
// scale.
#pragma once

#include "experiment/GridExecutor.h"
#include "rig/RigTrialSupervisor.h"
#include "rig/SimulatedRig.h"

#include <QElapsedTimer>
#include <QObject>
#include <QThread>
#include <QTimer>
#include <memory>

namespace coopdyna::rig {

// What the views draw: an immutable copy, published at most `snapshotRate` times per second.
struct RigSnapshot {
    double time = 0;                    // rig seconds
    std::vector<GroundPose> truePoses;  // the simulated robots
    std::vector<DriveCommand> commands; // the latest command per robot
    std::size_t contacts = 0;
    PauseCause pause = PauseCause::None;
};

class SimulatedRigWorker : public QObject {
    Q_OBJECT
public:
    SimulatedRigWorker(std::unique_ptr<RigTrialSupervisor> supervisor,
                       SimulatedRigSettings settings, double timeScale, double snapshotRate);
    ~SimulatedRigWorker() override;
    void start();
    void stop();
    void setTimeScale(double timeScale);

signals:
    void legEnded(const coopdyna::LegRecord& leg);
    void pauseChanged(coopdyna::rig::PauseCause cause);
    void snapshot(const coopdyna::rig::RigSnapshot& snapshot);
    void finished();

private:
    void tick();

    std::unique_ptr<RigTrialSupervisor> supervisor_;
    std::unique_ptr<SimulatedRig> rig_;
    std::unique_ptr<SimulatedRigLoop> loop_;
    std::unique_ptr<QTimer> timer_;
    QElapsedTimer wall_;
    double timeScale_;
    double snapshotPeriodMs_;
    double rigAtLastTick_ = 0;
    qint64 lastTickMs_ = 0;
    qint64 lastSnapshotMs_ = -1000000;
};

// The facade the app holds: owns the engine thread; signals arrive queued on the owner's thread.
class SimulatedRigRunner : public QObject {
    Q_OBJECT
public:
    SimulatedRigRunner(std::unique_ptr<RigTrialSupervisor> supervisor,
                       SimulatedRigSettings settings, double timeScale, double snapshotRate = 30.0,
                       QObject* parent = nullptr);
    ~SimulatedRigRunner() override;
    void start();
    void setTimeScale(double timeScale);

signals:
    void legEnded(const coopdyna::LegRecord& leg);
    void pauseChanged(coopdyna::rig::PauseCause cause);
    void snapshot(const coopdyna::rig::RigSnapshot& snapshot);
    void finished();

private:
    QThread thread_;
    SimulatedRigWorker* worker_; // deleted on its thread when the thread finishes
};

} // namespace coopdyna::rig
