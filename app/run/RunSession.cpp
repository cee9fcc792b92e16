#include "RunSession.h"

#include "GridBackend.h"
#include "files/SessionResume.h"

namespace coopdyna {

RunSession::RunSession(QObject* parent) : QObject(parent) {
    qRegisterMetaType<EngineState>();
    qRegisterMetaType<TeamSnapshotPtr>();
    qRegisterMetaType<LegRecord>();
    qRegisterMetaType<RunCause>();
    qRegisterMetaType<TrialSetup>();
    qRegisterMetaType<Maze>();
}

RunSession::~RunSession() {
    for (auto& b : backends_)
        b->disconnect(this);
}

std::unique_ptr<RunSession> RunSession::forStation(const RigBackendSettings& rig, QObject* parent) {
    auto session = std::make_unique<RunSession>(parent);
    session->add(std::make_unique<RigBackend>(rig));
    session->add(std::make_unique<GridBackend>());
    return session;
}

int RunSession::add(std::unique_ptr<RunBackend> backend) {
    RunBackend* b = backend.get();
    const int index = static_cast<int>(backends_.size());
    backends_.push_back(std::move(backend));
    auto shown = [this, index] { return index == current_; };
    connect(b, &RunBackend::stateChanged, this, [this, shown](EngineState s) {
        if (shown()) emit stateChanged(s);
    });
    connect(b, &RunBackend::snapshotReady, this, [this, shown](TeamSnapshotPtr s) {
        if (shown()) emit snapshotReady(std::move(s));
    });
    connect(b, &RunBackend::legEnded, this, [this, shown](const LegRecord& leg) {
        if (shown()) emit legEnded(leg);
    });
    connect(b, &RunBackend::frameReady, this,
            [this, shown](const QImage& frame) { emit frameReady(frame, shown()); });
    connect(b, &RunBackend::emergencyStopRequested, this, &RunSession::emergencyStopRequested);
    connect(b, &RunBackend::errorOccurred, this, &RunSession::errorOccurred);
    connect(b, &RunBackend::causeCleared, this, &RunSession::causeCleared);
    connect(b, &RunBackend::runStarted, this, &RunSession::runStarted);
    connect(b, &RunBackend::mazeChangeRefused, this, &RunSession::mazeChangeRefused);
    connect(b, &RunBackend::mazeChangeApplied, this, [this, b](long point, const QString& text) {
        emit mazeChangeApplied(point, text, b->traits().pointName);
    });
    connect(b, &RunBackend::placementAccepted, this, &RunSession::placementAccepted);
    connect(b, &RunBackend::sessionResumed, this,
            [this, index](const TrialSetup& setup, int run, long point) {
                select(index);
                emit sessionResumed(setup, run, point, index);
            });
    return index;
}

void RunSession::select(int index) {
    if (index < 0 || index >= backendCount()) return;
    current_ = index;
    emit stateChanged(current().state());
}

RunBackend* RunSession::camera() const {
    for (const auto& b : backends_)
        if (b->traits().camera) return b.get();
    return nullptr;
}

bool RunSession::anyRunGoing() const {
    for (const auto& b : backends_)
        if (b->runGoing()) return true;
    return false;
}

void RunSession::emergencyStop() {
    for (auto& b : backends_)
        b->emergencyStop();
}

void RunSession::preview(const RigSetup& setup) {
    for (auto& b : backends_)
        if (!b->runGoing()) b->preview(setup);
}

void RunSession::setCalibration(const CameraGroundMap& imageToGround) {
    for (auto& b : backends_)
        if (b->traits().camera) b->setCalibration(imageToGround);
}

void RunSession::stopAll() {
    for (auto& b : backends_)
        b->stop();
}

void RunSession::resumeSession(const QString& directory) {
    const std::optional<SessionKind> kind = sessionCheckpointKind(directory);
    for (auto& b : backends_)
        if (kind && b->traits().sessionKind == *kind) {
            b->resumeSession(directory);
            return;
        }
    // No kind to go by: the grid executor's reader names what is wrong with the folder.
    for (auto& b : backends_)
        if (b->traits().sessionKind == SessionKind::Grid) {
            b->resumeSession(directory);
            return;
        }
    current().resumeSession(directory);
}

} // namespace coopdyna
