#include "rig/HardwareRig.h"

#include "radio/RadioLink.h"
#include "rig/LatestPoses.h"
#include "vision/MarkerTracker.h"
#include "vision/VideoCaptureSource.h"

#include <QElapsedTimer>
#include <QLoggingCategory>
#include <algorithm>
#include <chrono>
#include <stdexcept>

Q_LOGGING_CATEGORY(lcHardwareRig, "coopdyna.rig.hardware")

namespace coopdyna::rig {

// Lives on the tracking thread, where the capture delivers its frames: each frame is tracked into
// the rig's LatestPoses (once a show or a trial has configured it); a copy of the newest goes to
// the owner for display, one in flight.
class RigTracker : public QObject {
    Q_OBJECT
public:
    RigTracker(double displayFps, std::shared_ptr<std::atomic<bool>> displayPending,
               std::shared_ptr<std::atomic<long>> tracked)
        : displayIntervalMs_(displayFps > 0 ? static_cast<qint64>(1000.0 / displayFps) : -1),
          displayPending_(std::move(displayPending)), tracked_(std::move(tracked)) {
        clock_.start();
    }

    void configure(std::shared_ptr<MarkerTracker> tracker, RobotMarkerConfig markers,
                   std::shared_ptr<LatestPoses> poses) {
        tracker_ = std::move(tracker);
        markers_ = std::move(markers);
        poses_ = std::move(poses);
        found_.clear();
        if (!cameraError_.empty()) poses_->reportCameraError(cameraError_);
    }
    void detach() {
        tracker_.reset();
        poses_.reset();
        found_.clear();
        trackingMs_ = 0;
    }
    void setCalibration(const CameraGroundMap& h) {
        if (tracker_) tracker_ = std::make_shared<MarkerTracker>(markers_, h);
    }
    void cameraFailed(const QString& message) {
        cameraError_ = message.toStdString();
        if (poses_) poses_->reportCameraError(cameraError_); // named in the pause it causes
    }

    void track(const VideoFrame& frame) {
        cameraError_.clear();
        if (tracker_ && poses_) {
            const auto t0 = std::chrono::steady_clock::now();
            std::vector<std::optional<GroundPose>> seen;
            for (const RobotObservation& o : tracker_->track(frame.image, frame.timeS))
                seen.push_back(o.found ? std::optional<GroundPose>(o.pose) : std::nullopt);
            poses_->publish(seen, frame.capturedNs);
            ++*tracked_;
            trackingMs_ =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                    .count();
            found_.resize(seen.size(), 0);
            for (std::size_t i = 0; i < seen.size(); ++i)
                found_[i] += seen[i] ? 1 : 0;
        }
        if (const qint64 ms = clock_.elapsed() - windowStartMs_; ms >= 500) {
            QList<double> rates;
            for (const long n : found_)
                rates << n / (ms / 1000.0);
            found_.assign(found_.size(), 0);
            windowStartMs_ = clock_.elapsed();
            emit posesPerSecond(rates);
        }
        if (displayIntervalMs_ >= 0 && clock_.elapsed() - lastDisplayMs_ >= displayIntervalMs_ &&
            !displayPending_->exchange(true)) {
            lastDisplayMs_ = clock_.elapsed();
            emit displayFrame(frame, trackingMs_);
        }
    }

signals:
    void displayFrame(const coopdyna::VideoFrame& frame, double trackingMs);
    void posesPerSecond(const QList<double>& rates);

private:
    qint64 displayIntervalMs_;
    std::shared_ptr<std::atomic<bool>> displayPending_;
    std::shared_ptr<std::atomic<long>> tracked_;
    std::shared_ptr<MarkerTracker> tracker_;
    RobotMarkerConfig markers_;
    std::shared_ptr<LatestPoses> poses_;
    std::string cameraError_; // until a frame comes again
    QElapsedTimer clock_;
    qint64 lastDisplayMs_ = -1000;
    qint64 windowStartMs_ = 0;
    double trackingMs_ = 0;
    std::vector<long> found_;
};

// What a stopped or replaced runner leaves to the teardown thread, ended in this order: the runner
// (a trial's: every robot gets stop; the engine thread ends), the link, when it goes too (a round
// of stop frames, the port closes, the radio thread ends), then the poses (unless the tracker still
// holds them until its queued detach or configure).
struct HardwareTrialParts {
    std::unique_ptr<RigTrialRunner> runner;
    std::unique_ptr<radio::RadioLink> link;
    std::shared_ptr<LatestPoses> poses;
    ~HardwareTrialParts() {
        runner.reset();
        link.reset();
    }
};

namespace {
// The shown trial's cycles per second (each makes a snapshot of the team; the display needs few).
constexpr double kShowRate = 15.0;
} // namespace

HardwareRig::HardwareRig(HardwareRigSettings settings, QObject* parent)
    : Rig(parent), settings_(std::move(settings)) {
    qRegisterMetaType<VideoFrame>();
    qRegisterMetaType<LegRecord>();
    qRegisterMetaType<coopdyna::rig::PauseCause>();
    tracker_ = new RigTracker(settings_.displayFps, displayPending_, framesTracked_);
    CaptureSettings capture;
    capture.source = parseVideoSource(settings_.camera);
    capture.realTimeFiles = true;
    capture_ = new VideoCaptureSource(capture);
    tracker_->moveToThread(&trackingThread_);
    capture_->moveToThread(&trackingThread_);
    // On the tracking thread: frames never pass through the owner's thread.
    connect(capture_, &FrameSource::frameReady, tracker_, &RigTracker::track, Qt::DirectConnection);
    connect(capture_, &FrameSource::error, tracker_, &RigTracker::cameraFailed,
            Qt::DirectConnection);
    // To the owner, queued.
    connect(tracker_, &RigTracker::displayFrame, this, &HardwareRig::displayFrame,
            Qt::QueuedConnection);
    connect(tracker_, &RigTracker::posesPerSecond, this, &HardwareRig::posesPerSecond,
            Qt::QueuedConnection);
    connect(capture_, &FrameSource::fpsMeasured, this, &HardwareRig::cameraFps,
            Qt::QueuedConnection);
    connect(capture_, &FrameSource::error, this, &HardwareRig::cameraError, Qt::QueuedConnection);
    connect(capture_, &FrameSource::endOfStream, this, &HardwareRig::cameraEnded,
            Qt::QueuedConnection);
    trackingThread_.setObjectName(QStringLiteral("tracking"));
    trackingThread_.start();
    QMetaObject::invokeMethod(
        capture_, [c = capture_] { c->start(); }, Qt::QueuedConnection);
}

HardwareRig::~HardwareRig() {
    stopTrial();
    retire(true); // the shown trial's runner, then the link: stop frames, the port closed
    waitForTeardown();
    // The capture (its reader gives up within its FFmpeg timeouts) and the tracker end on their
    // own thread; never terminate().
    QMetaObject::invokeMethod(
        tracker_,
        [c = capture_, t = tracker_] {
            delete c;
            delete t;
        },
        Qt::BlockingQueuedConnection);
    trackingThread_.quit();
    trackingThread_.wait();
}

QString HardwareRig::trackerFor(int robots, const CameraGroundMap& calibration,
                                std::shared_ptr<MarkerTracker>& tracker,
                                RobotMarkerConfig& used) const {
    if (static_cast<int>(settings_.markers.robots.size()) < robots)
        return QStringLiteral("the markers describe only %1 robots; the trial needs %2")
            .arg(settings_.markers.robots.size())
            .arg(robots);
    used = settings_.markers;
    used.robots.resize(static_cast<std::size_t>(robots));
    try {
        tracker = std::make_shared<MarkerTracker>(used, calibration);
    } catch (const std::invalid_argument& e) {
        return QStringLiteral("markers: %1").arg(QString::fromUtf8(e.what()));
    }
    return {};
}

QString HardwareRig::startTrial(std::unique_ptr<RigTrialSupervisor> supervisor,
                                const CameraGroundMap& calibration, RigTrialRunnerSettings runner) {
    const int robots = static_cast<int>(supervisor->robots().size());
    std::shared_ptr<MarkerTracker> tracker;
    RobotMarkerConfig used;
    if (QString e = trackerFor(robots, calibration, tracker, used); !e.isEmpty()) return e;
    stopTrial();
    install(std::move(supervisor), robots, std::move(tracker), std::move(used), std::move(runner),
            true);
    return {};
}

QString HardwareRig::show(std::unique_ptr<RigTrialSupervisor> supervisor,
                          const CameraGroundMap& calibration, RigTrialRunnerSettings observer) {
    if (trialRunning()) return QStringLiteral("a trial runs");
    const int robots = static_cast<int>(supervisor->robots().size());
    std::shared_ptr<MarkerTracker> tracker;
    RobotMarkerConfig used;
    if (QString e = trackerFor(robots, calibration, tracker, used); !e.isEmpty()) return e;
    install(std::move(supervisor), robots, std::move(tracker), std::move(used), std::move(observer),
            false);
    return {};
}

void HardwareRig::install(std::unique_ptr<RigTrialSupervisor> supervisor, int robots,
                          std::shared_ptr<MarkerTracker> tracker, RobotMarkerConfig used,
                          RigTrialRunnerSettings runner, bool trial) {
    const bool devices = !link_ || robots_ != robots;
    retire(devices);
    if (devices) {
        waitForTeardown(); // the port must be closed before it is opened again
        robots_ = robots;
        poses_ = std::make_shared<LatestPoses>(robots, settings_.staleAfter);
        radio::RadioLinkSettings radio;
        radio.portName = settings_.serial;
        radio.baud = settings_.baud;
        radio.robots = robots;
        link_ = std::make_unique<radio::RadioLink>(radio);
        connect(link_.get(), &radio::RadioLink::errorOccurred, this, &HardwareRig::radioError);
        connect(link_.get(), &radio::RadioLink::connected, this, &HardwareRig::radioConnected);
        if (emergencyStop_) link_->setEmergencyStop(true);
        link_->connectToPort();
        liveLink_.store(link_.get());
        qCInfo(lcHardwareRig) << "tracking" << robots << "robots; radio link to"
                              << settings_.serial;
    }
    QMetaObject::invokeMethod(
        tracker_,
        [t = tracker_, tracker = std::move(tracker), used = std::move(used), poses = poses_] {
            t->configure(tracker, used, poses);
        },
        Qt::QueuedConnection);

    runner.controlRate = trial ? settings_.controlRate : std::min(settings_.controlRate, kShowRate);
    runner.decide = trial;
    runner_ =
        std::make_unique<RigTrialRunner>(std::move(supervisor), *poses_, *link_, std::move(runner));
    trial_ = trial;
    finished_ = false;
    if (trial) {
        // Not through the runner: a leg that ended before the stop's last look is recorded even
        // when its event was still queued as the runner went to the teardown thread.
        runner_->forwardLegs(this, [this](const LegRecord& leg) { emit legEnded(leg); });
        connect(runner_.get(), &RigTrialRunner::pauseChanged, this, &HardwareRig::pauseChanged);
        connect(runner_.get(), &RigTrialRunner::pauseReported, this, &HardwareRig::pauseReported);
        connect(runner_.get(), &RigTrialRunner::finished, this, [this] {
            finished_ = true;
            emit finished();
        });
    }
    runner_->start();
}

void HardwareRig::retire(bool devices) {
    waitForTeardown(); // one at a time: a stopped trial's stop frames come before what follows
    auto parts = std::make_unique<HardwareTrialParts>();
    if (runner_) QObject::disconnect(runner_.get(), nullptr, this, nullptr);
    parts->runner = std::move(runner_);
    trial_ = finished_ = false;
    if (devices && link_) {
        liveLink_.store(nullptr);
        QObject::disconnect(link_.get(), nullptr, this, nullptr);
        parts->link = std::move(link_);
        parts->poses = std::move(poses_);
        robots_ = 0;
        QMetaObject::invokeMethod(
            tracker_, [t = tracker_] { t->detach(); }, Qt::QueuedConnection);
    }
    if (!parts->runner && !parts->link) return;
    HardwareTrialParts* ending = parts.release();
    teardown_.reset(QThread::create([ending] { delete ending; }));
    teardown_->setObjectName(QStringLiteral("teardown"));
    // Ended on the teardown thread, so they must live there (their queued events go with them).
    if (ending->runner) ending->runner->moveToThread(teardown_.get());
    if (ending->link) ending->link->moveToThread(teardown_.get());
    teardown_->start();
}

void HardwareRig::stopTrial(std::function<void(const RigTrialSupervisor&)> last) {
    if (!runner_ || !trial_) return;
    runner_->stopThen(std::move(last)); // queued before the teardown's own stop
    retire(false);
    qCInfo(lcHardwareRig) << "trial stopped; its runner ends on the teardown thread";
}

void HardwareRig::setEmergencyStop(bool engaged) {
    emergencyStop_ = engaged;
    if (link_) link_->setEmergencyStop(engaged);
    if (runner_ && trial_) runner_->setEmergencyStop(engaged);
}

void HardwareRig::withSupervisor(std::function<void(RigTrialSupervisor&)> f) {
    if (runner_ && trial_) runner_->withSupervisor(std::move(f));
}

void HardwareRig::setPaused(bool paused, std::function<void(const RigTrialSupervisor&)> then) {
    if (runner_ && trial_) runner_->setOperatorPause(paused, std::move(then));
}

void HardwareRig::setCalibration(const CameraGroundMap& calibration) {
    QMetaObject::invokeMethod(
        tracker_, [t = tracker_, calibration] { t->setCalibration(calibration); },
        Qt::QueuedConnection);
}

bool HardwareRig::linkUp() const {
    const radio::RadioLink* link = liveLink_.load();
    return link && link->isConnected();
}

QString HardwareRig::describe() const {
    return QStringLiteral("hardware, camera %1, radio %2").arg(settings_.camera, settings_.serial);
}

void HardwareRig::displayFrameTaken() {
    displayPending_->store(false);
}

std::vector<double> HardwareRig::takeLatencySamples() {
    return link_ ? link_->takeLatencySamples() : std::vector<double>{};
}

bool HardwareRig::tearingDown() const {
    return teardown_ && !teardown_->isFinished();
}

void HardwareRig::waitForTeardown() {
    if (!teardown_) return;
    teardown_->wait();
    teardown_.reset();
}

} // namespace coopdyna::rig

#include "HardwareRig.moc"
