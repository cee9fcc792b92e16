#include "SimulatedStationRig.h"

#include "RigSnapshot.h"
#include "StationCameraPoseSource.h"
#include "rig/SimulatedRig.h"

#include <QElapsedTimer>
#include <QTimer>
#include <algorithm>
#include <stdexcept>

namespace coopdyna {

namespace {
constexpr const char* kSimCameraGone = "the simulated camera delivers no frames";
constexpr const char* kSimLinkCut = "radio: the simulated link is cut";
} // namespace

// Lives on the "rig" thread. Stepped from a 10 ms timer: rig time follows the wall clock times the
// scale, at most 50 ms of wall time per tick (a slow machine falls behind instead of freezing).
class SimulatedStationWorker : public QObject {
    Q_OBJECT
public:
    SimulatedStationWorker(SimulatedStationRigSettings settings,
                           std::shared_ptr<std::atomic<bool>> displayPending,
                           std::shared_ptr<std::atomic<bool>> linkCut)
        : settings_(std::move(settings)), displayPending_(std::move(displayPending)),
          linkCut_(std::move(linkCut)) {}

    // Robots, link and camera built here (the camera's textures take a while: never on the owner's
    // thread), each robot at the centre of the cell the supervisor has it in: its home, or its
    // checkpoint cell (a checkpoint is written only when every robot has arrived).
    void install(std::unique_ptr<rig::RigTrialSupervisor> supervisor,
                 const CameraGroundMap& calibration, rig::RigTrialRunnerSettings observer,
                 bool decide) {
        std::unique_ptr<rig::SimulatedRig> rig;
        StationCameraPoseSource* camera = nullptr;
        try {
            const Maze& maze = supervisor->team().maze();
            const std::uint64_t seed = supervisor->team().config().seed;
            std::vector<Cell> starts;
            for (const RobotRun& r : supervisor->robots())
                starts.push_back(r.agent.position());
            rig::SimulatedRigSettings s;
            s.physics = settings_.robots.physics;
            s.baud = settings_.baud;
            s.seed = seed;
            s.trackingRate = settings_.trackingRate;
            rig = std::make_unique<rig::SimulatedRig>(maze, starts, s);
            auto source = std::make_unique<StationCameraPoseSource>(
                rig->arena(), settings_.markers, stationCameraOptions(maze, seed), calibration);
            camera = source.get();
            rig->setPoseSource(std::move(source));
        } catch (const std::exception& e) {
            emit refused(QString::fromUtf8(e.what()));
            return;
        }
        loop_.reset();
        rig_ = std::move(rig);
        supervisor_ = std::move(supervisor);
        camera_ = camera;
        observer_ = std::move(observer);
        camera_->setCameraGone(cameraGone_);
        rig_->setLinkCut(linkCut_->load());
        for (const auto& [robot, keep] : dropouts_)
            camera_->setTrackingDropout(robot, keep);
        supervisor_->onLegEnded = [this](const LegRecord& leg) { emit legEnded(leg); };
        supervisor_->onPauseChanged = [this](rig::PauseCause cause) {
            emit pauseChanged(cause);
            emit pauseReported(QString::fromStdString(supervisor_->pauseReason()));
        };
        loop_ = std::make_unique<rig::SimulatedRigLoop>(*rig_, *supervisor_);
        loop_->setTimeScale(timeScale_);
        mode_ = decide ? Mode::Decide : Mode::Show;
        lastCycle_ = -1;
        lastFrameIndex_ = -1;
        lastPreviewMs_ = -1000;
        windowFrames_ = 0; // the new camera counts from zero
        windowTracked0_.assign(static_cast<std::size_t>(rig_->arena().robotCount()), 0);
        if (!timer_) {
            wall_.start();
            timer_ = std::make_unique<QTimer>();
            timer_->setTimerType(Qt::PreciseTimer);
            timer_->setInterval(10);
            connect(timer_.get(), &QTimer::timeout, this, &SimulatedStationWorker::tick);
            timer_->start();
        }
        window_.start();
        lastTickMs_ = wall_.elapsed();
        // The first picture, before any decision: the robots where the rig has put them.
        if (observer_.onCycle) {
            std::vector<std::optional<GroundPose>> placed;
            for (int r = 0; r < rig_->arena().robotCount(); ++r)
                placed.emplace_back(rig_->arena().robot(r).pose());
            observer_.onCycle(*supervisor_, placed,
                              std::vector<DriveCommand>(placed.size(), DriveCommand::stop()));
        }
    }

    // No more decisions: every robot gets stop and coasts to rest; the camera goes on.
    void stop(const std::function<void(const rig::RigTrialSupervisor&)>& last) {
        if (!rig_ || !supervisor_) return;
        rig_->stopAll();
        if (mode_ != Mode::Show && last) last(*supervisor_);
        mode_ = Mode::Show;
    }

    // The simulated world waits with the trial; the robots get stop first.
    void setPaused(bool paused, const std::function<void(const rig::RigTrialSupervisor&)>& then) {
        if (!rig_ || !supervisor_) return;
        if (paused && mode_ == Mode::Decide) {
            rig_->stopAll();
            mode_ = Mode::Paused;
            if (then) then(*supervisor_);
        } else if (!paused && mode_ == Mode::Paused) {
            mode_ = Mode::Decide;
            lastTickMs_ = wall_.elapsed();
        }
    }

    void withSupervisor(const std::function<void(rig::RigTrialSupervisor&)>& f) {
        if (supervisor_) f(*supervisor_);
    }
    void setEmergencyStop(bool engaged) {
        if (supervisor_) supervisor_->setEmergencyStop(engaged);
        if (rig_ && engaged) rig_->stopAll();
        if (engaged && mode_ == Mode::Paused) mode_ = Mode::Decide; // the stop is the trial's state
    }
    void setCalibration(const CameraGroundMap& h) {
        if (camera_) camera_->setCalibration(h);
    }
    void setTimeScale(double scale) {
        timeScale_ = scale;
        if (loop_) loop_->setTimeScale(scale);
    }
    void setCameraGone(bool gone) {
        cameraGone_ = gone;
        if (camera_) camera_->setCameraGone(gone);
    }
    void setLinkCut(bool cut) {
        if (rig_) rig_->setLinkCut(cut);
    }
    void setTrackingDropout(int robot, int keepOneIn) {
        std::erase_if(dropouts_, [robot](const auto& d) { return d.first == robot; });
        dropouts_.emplace_back(robot, keepOneIn);
        if (camera_) camera_->setTrackingDropout(robot, keepOneIn);
    }
    void shutdown() {
        timer_.reset();
        if (rig_) rig_->stopAll();
    }

signals:
    void displayFrame(const coopdyna::VideoFrame& frame, double trackingMs);
    void posesPerSecond(const QList<double>& rates);
    void cameraFps(double fps);
    void legEnded(const coopdyna::LegRecord& leg);
    void pauseChanged(coopdyna::rig::PauseCause cause);
    void pauseReported(const QString& reason);
    void finished();
    void refused(const QString& message);

private:
    enum class Mode { Show, Decide, Paused };

    void observe(const std::vector<DriveCommand>& commands) {
        if (observer_.onCycle) observer_.onCycle(*supervisor_, camera_->lastPoses(), commands);
    }

    void tick() {
        if (!rig_ || !supervisor_ || !loop_) return;
        const qint64 nowMs = wall_.elapsed();
        const double wallDelta = std::clamp((nowMs - lastTickMs_) / 1000.0, 0.0, 0.05);
        lastTickMs_ = nowMs;
        const double until = rig_->time() + wallDelta * timeScale_;
        if (mode_ == Mode::Decide) {
            // The observer sees every control cycle (a checkpoint is due at the first one with
            // every robot arrived).
            const bool done = loop_->runUntil(until, [this](const rig::SimulatedRig&) {
                if (loop_->cycles() == lastCycle_) return;
                lastCycle_ = loop_->cycles();
                observe(loop_->lastCommands());
            });
            if (done) {
                rig_->stopAll();
                mode_ = Mode::Show;
                emit finished();
            }
        } else if (mode_ == Mode::Show) {
            // Robots come to rest on stop commands; the camera shows them (the preview).
            while (rig_->time() < until)
                rig_->step();
            if (nowMs - lastPreviewMs_ >= kPreviewIntervalMs) {
                lastPreviewMs_ = nowMs;
                camera_->poses(rig_->time());
                observe(
                    std::vector<DriveCommand>(supervisor_->robots().size(), DriveCommand::stop()));
            }
        }
        measure();
        showFrame(nowMs);
        // The observer's snapshots stopped `--planning auto`'s thread: it plans on until the next
        // tick's cycles.
        if (mode_ == Mode::Decide) supervisor_->resumePlanning();
    }

    // Rates over windows of at least half a second of wall time.
    void measure() {
        const qint64 windowMs = window_.elapsed();
        if (windowMs < 500) return;
        const double s = windowMs / 1000.0;
        emit cameraFps(cameraGone_ ? 0.0 : (camera_->frameCount() - windowFrames_) / s);
        const std::vector<long>& tracked = camera_->trackedFrames();
        windowTracked0_.resize(tracked.size(), 0);
        QList<double> rates;
        for (std::size_t i = 0; i < tracked.size(); ++i) {
            rates << (cameraGone_ ? 0.0 : (tracked[i] - windowTracked0_[i]) / s);
            windowTracked0_[i] = tracked[i];
        }
        emit posesPerSecond(rates);
        windowFrames_ = camera_->frameCount();
        window_.start();
    }

    // The newest frame only, at most 30 a second, and only when the owner has taken the previous.
    void showFrame(qint64 nowMs) {
        const long index = camera_->frameCount();
        if (cameraGone_ || index == lastFrameIndex_ || camera_->lastFrame().empty() ||
            nowMs - lastFrameMs_ < kPublishIntervalMs || displayPending_->exchange(true))
            return;
        lastFrameIndex_ = index;
        lastFrameMs_ = nowMs;
        emit displayFrame(VideoFrame{camera_->lastFrame().clone(), rig_->time(), index, 0},
                          camera_->lastTrackingMs());
    }

    SimulatedStationRigSettings settings_;
    std::shared_ptr<std::atomic<bool>> displayPending_;
    std::shared_ptr<std::atomic<bool>> linkCut_;
    double timeScale_ = settings_.timeScale;
    std::unique_ptr<rig::RigTrialSupervisor> supervisor_;
    std::unique_ptr<rig::SimulatedRig> rig_;
    StationCameraPoseSource* camera_ = nullptr; // owned by rig_
    std::unique_ptr<rig::SimulatedRigLoop> loop_;
    rig::RigTrialRunnerSettings observer_;
    std::unique_ptr<QTimer> timer_;
    Mode mode_ = Mode::Show;
    bool cameraGone_ = false;
    std::vector<std::pair<int, int>> dropouts_; // drills: (robot, keepOneIn)
    QElapsedTimer wall_;
    qint64 lastTickMs_ = 0;
    qint64 lastPreviewMs_ = -1000;
    qint64 lastFrameMs_ = -1000;
    long lastCycle_ = -1;
    long lastFrameIndex_ = -1;
    QElapsedTimer window_;
    long windowFrames_ = 0;
    std::vector<long> windowTracked0_;
};

SimulatedStationRig::SimulatedStationRig(SimulatedStationRigSettings settings, QObject* parent)
    : rig::Rig(parent), settings_(std::move(settings)), timeScale_(settings_.timeScale),
      worker_(new SimulatedStationWorker(settings_, displayPending_, linkCut_)) {
    qRegisterMetaType<VideoFrame>();
    qRegisterMetaType<LegRecord>();
    qRegisterMetaType<rig::PauseCause>();
    worker_->moveToThread(&thread_);
    connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
    constexpr auto queued = Qt::QueuedConnection;
    using W = SimulatedStationWorker;
    connect(worker_, &W::displayFrame, this, &SimulatedStationRig::displayFrame, queued);
    connect(worker_, &W::posesPerSecond, this, &SimulatedStationRig::posesPerSecond, queued);
    connect(worker_, &W::cameraFps, this, &SimulatedStationRig::cameraFps, queued);
    connect(worker_, &W::legEnded, this, &SimulatedStationRig::legEnded, queued);
    connect(worker_, &W::pauseChanged, this, &SimulatedStationRig::pauseChanged, queued);
    connect(worker_, &W::pauseReported, this, &SimulatedStationRig::pauseReported, queued);
    connect(
        worker_, &W::refused, this,
        [this](const QString& message) {
            trialRunning_ = false;
            emit trialRefused(message);
        },
        queued);
    connect(
        worker_, &W::finished, this,
        [this] {
            trialRunning_ = false;
            emit finished();
        },
        queued);
    thread_.setObjectName(QStringLiteral("rig"));
    thread_.start();
}

SimulatedStationRig::~SimulatedStationRig() {
    QMetaObject::invokeMethod(worker_, &SimulatedStationWorker::shutdown,
                              Qt::BlockingQueuedConnection);
    thread_.quit();
    thread_.wait();
}

template <typename F> void SimulatedStationRig::toWorker(F f) {
    QMetaObject::invokeMethod(
        worker_, [w = worker_, f = std::move(f)] { f(*w); }, Qt::QueuedConnection);
}

QString SimulatedStationRig::install(std::unique_ptr<rig::RigTrialSupervisor> supervisor,
                                     const CameraGroundMap& calibration,
                                     rig::RigTrialRunnerSettings observer, bool decide) {
    const std::size_t robots = supervisor->robots().size();
    if (settings_.markers.robots.size() < robots)
        return QStringLiteral("the markers describe only %1 robots; the trial needs %2")
            .arg(settings_.markers.robots.size())
            .arg(robots);
    trialRunning_ = decide;
    // A std::function must be copyable: the supervisor travels in a shared holder.
    auto held = std::make_shared<std::unique_ptr<rig::RigTrialSupervisor>>(std::move(supervisor));
    toWorker(
        [held, calibration, observer = std::move(observer), decide](SimulatedStationWorker& w) {
            w.install(std::move(*held), calibration, observer, decide);
        });
    return {};
}

QString SimulatedStationRig::show(std::unique_ptr<rig::RigTrialSupervisor> supervisor,
                                  const CameraGroundMap& calibration,
                                  rig::RigTrialRunnerSettings observer) {
    if (trialRunning_) return QStringLiteral("a trial runs");
    return install(std::move(supervisor), calibration, std::move(observer), false);
}

QString SimulatedStationRig::startTrial(std::unique_ptr<rig::RigTrialSupervisor> supervisor,
                                        const CameraGroundMap& calibration,
                                        rig::RigTrialRunnerSettings runner) {
    stopTrial();
    return install(std::move(supervisor), calibration, std::move(runner), true);
}

void SimulatedStationRig::stopTrial(std::function<void(const rig::RigTrialSupervisor&)> last) {
    if (!trialRunning_) return;
    trialRunning_ = false;
    toWorker([last = std::move(last)](SimulatedStationWorker& w) { w.stop(last); });
}

void SimulatedStationRig::waitForStop() {
    QMetaObject::invokeMethod(
        worker_, [] {}, Qt::BlockingQueuedConnection);
}

void SimulatedStationRig::setPaused(bool paused,
                                    std::function<void(const rig::RigTrialSupervisor&)> then) {
    toWorker(
        [paused, then = std::move(then)](SimulatedStationWorker& w) { w.setPaused(paused, then); });
}

void SimulatedStationRig::withSupervisor(std::function<void(rig::RigTrialSupervisor&)> f) {
    toWorker([f = std::move(f)](SimulatedStationWorker& w) { w.withSupervisor(f); });
}

void SimulatedStationRig::setEmergencyStop(bool engaged) {
    toWorker([engaged](SimulatedStationWorker& w) { w.setEmergencyStop(engaged); });
}

void SimulatedStationRig::setCalibration(const CameraGroundMap& h) {
    toWorker([h](SimulatedStationWorker& w) { w.setCalibration(h); });
}

QString SimulatedStationRig::describe() const {
    return QStringLiteral("simulated, time scale %1").arg(timeScale_);
}

std::optional<CameraGroundMap> SimulatedStationRig::ownCalibration(const Maze& maze) const {
    return CameraGroundMap(stationCameraHomography(maze));
}

void SimulatedStationRig::setTimeScale(double timeScale) {
    timeScale_ = std::clamp(timeScale, 0.01, 100.0);
    toWorker([s = timeScale_](SimulatedStationWorker& w) { w.setTimeScale(s); });
}

void SimulatedStationRig::setCameraGone(bool gone) {
    toWorker([gone](SimulatedStationWorker& w) { w.setCameraGone(gone); });
    if (gone) emit cameraError(QString::fromLatin1(kSimCameraGone));
}

void SimulatedStationRig::setLinkCut(bool cut) {
    linkCut_->store(cut);
    toWorker([cut](SimulatedStationWorker& w) { w.setLinkCut(cut); });
    if (cut)
        emit radioError(QString::fromLatin1(kSimLinkCut));
    else
        emit radioConnected();
}

void SimulatedStationRig::setTrackingDropout(int robot, int keepOneIn) {
    toWorker(
        [robot, keepOneIn](SimulatedStationWorker& w) { w.setTrackingDropout(robot, keepOneIn); });
}

} // namespace coopdyna

#include "SimulatedStationRig.moc"
