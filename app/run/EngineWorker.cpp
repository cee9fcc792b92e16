#include "EngineWorker.h"

#include "files/RecordingFile.h"
#include "files/SessionResume.h"
#include "learning/WorldModel.h"

#include <QLoggingCategory>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

Q_LOGGING_CATEGORY(lcEngine, "coopdyna.gui.engine")

namespace coopdyna {

QString checkTrialSetup(const Maze& maze, const ExperimentConfig& config) {
    if (const auto e = validate(config)) return QString::fromStdString(*e);
    if (maze.rows() < 1 || maze.cols() < 1) return QStringLiteral("the maze is empty");
    if (maze.isObstacle(maze.goal())) return QStringLiteral("the goal is on an obstacle");
    const std::vector<Cell> homes = robotHomes(maze, config.robots);
    if (static_cast<int>(homes.size()) != config.robots)
        return QStringLiteral("the maze has no room for %1 robots").arg(config.robots);
    for (std::size_t r = 0; r < homes.size(); ++r)
        if (!shortestPathLength(maze, homes[r], maze.goal()))
            return QStringLiteral("robot %1 cannot reach the goal from its home (%2, %3)")
                .arg(r + 1)
                .arg(homes[r].row)
                .arg(homes[r].col);
    return {};
}

QString checkRunChange(const Maze& current, const Maze& next,
                       const std::vector<RobotCell>& robots) {
    const std::optional<MazeChange> change = mazeChange(current, next);
    if (!change)
        return QStringLiteral("only obstacles and the goal can change while a run is going");
    if (next.isObstacle(next.goal())) return QStringLiteral("the goal cannot be an obstacle");
    for (const RobotCell& r : robots)
        if (next.isObstacle(r.cell))
            return QStringLiteral("cannot make %1 an obstacle: robot %2 %3")
                .arg(QString::fromStdString(cellText(r.cell)))
                .arg(r.robot)
                .arg(r.driving ? QStringLiteral("is driving into it")
                               : QStringLiteral("stands on it"));
    for (const RobotCell& r : robots) {
        if (!r.active) continue;
        if (!shortestPathLength(next, r.cell, next.goal()))
            return QStringLiteral("the change would leave robot %1 no way from %2 to the goal %3")
                .arg(r.robot)
                .arg(QString::fromStdString(cellText(r.cell)),
                     QString::fromStdString(cellText(next.goal())));
        if (!shortestPathLength(next, r.cell, r.home))
            return QStringLiteral("the change would leave robot %1 no way from %2 to its home %3")
                .arg(r.robot)
                .arg(QString::fromStdString(cellText(r.cell)),
                     QString::fromStdString(cellText(r.home)));
    }
    return {};
}

EngineWorker::EngineWorker(std::shared_ptr<std::atomic<bool>> abort, QObject* parent)
    : QObject(parent), abort_(std::move(abort)), timer_(new QTimer(this)),
      session_(new RunLedger(SessionKind::Grid, this)) {
    timer_->setTimerType(Qt::PreciseTimer);
    connect(timer_, &QTimer::timeout, this, &EngineWorker::onTimer);
    connect(session_, &RunLedger::errorOccurred, this, &EngineWorker::errorOccurred);
}

EngineWorker::~EngineWorker() {
    flushRecording();
    session_->close(); // what is posted is written while this worker is whole
}

void EngineWorker::setSetup(const TrialSetup& setup) {
    setup_ = setup;
}

// Announced once the session's files hold what was posted before (a paused, stopped or finished
// run's checkpoint and events are on disk when the window hears of it), in the order of the
// changes.
void EngineWorker::setState(EngineState state) {
    if (state == state_) return;
    state_ = state;
    qCInfo(lcEngine) << "state" << engineStateName(state);
    session_->afterWrites([this, state] { emit stateChanged(state); });
}

void EngineWorker::recordFinished() {
    record(sessionEvent(
               SessionEventType::Finished, RunCause::Finished,
               tr("run %1 finished after %2 ticks").arg(session_->run()).arg(executor_->ticks()))
               .with("run", session_->run())
               .with("tick", executor_->ticks()));
}

void EngineWorker::restartClock() {
    clock_.start();
    ticksSinceClock_ = 0;
}

void EngineWorker::setTicksPerSecond(double ticksPerSecond) {
    ticksPerSecond_ = ticksPerSecond > 0 ? ticksPerSecond : 0;
    restartClock();
    if (state_ == EngineState::Running)
        timer_->start(
            ticksPerSecond_ > 0 ? std::clamp(static_cast<int>(1000 / ticksPerSecond_), 1, 50) : 0);
}

bool EngineWorker::beginRun() {
    if (!setup_) {
        emit errorOccurred(RunCause::Setup,
                           tr("Nothing to run: no maze and parameters were given"));
        return false;
    }
    if (const QString problem = checkTrialSetup(setup_->maze, setup_->config); !problem.isEmpty()) {
        emit errorOccurred(RunCause::Setup, tr("Cannot start: %1").arg(problem));
        return false;
    }
    try {
        auto executor =
            std::make_unique<GridExecutor>(setup_->maze, setup_->config, session_->run() + 1);
        executor_ = std::move(executor);
    } catch (const std::exception& e) {
        emit errorOccurred(RunCause::Setup,
                           tr("Cannot start: %1").arg(QString::fromUtf8(e.what())));
        return false;
    }
    changes_.clear();
    // The run's files and its start's checkpoint (of the same fresh executor) on the recorder.
    session_->beginRun(*setup_);
    checkpointClock_.start();
    attachExecutor();
    attachRecording(nullptr);
    windowTicks_ = 0;
    windowPlanningSteps_ = 0;
    publishClock_.start();
    emit runStarted(session_->run(), session_->directory());
    return true;
}

void EngineWorker::attachExecutor() {
    headings_.assign(static_cast<std::size_t>(setup_->config.robots), 0.0);
    executor_->onLegEnded = [this](const LegRecord& leg) {
        session_->recordLeg(leg);
        legEndedInTick_ = true;
        emit legEnded(leg);
    };
    executor_->onTrace = [this](const TraceRecord& t) {
        if (t.action) headings_[static_cast<std::size_t>(t.robot - 1)] = headingOf(*t.action);
    };
}

// As `coopdyna-cli experiment --checkpoint`, after whole ticks only (a leg's callback comes
// mid-tick), counting the legs.csv rows posted before it; but after a tick in which a leg ended at
// most once a second: a big team's checkpoint is megabytes (64x64, 16 robots: 4.3 MB, ~43 ms), and
// a leg ends every few ticks. Always at the start of a run (RunLedger::beginRun), on pause, stop,
// E-STOP and at the end. The text is made here, between ticks; the recorder thread writes it.
// Rows after the checkpoint are cut on --resume and written again (the run is deterministic).
void EngineWorker::checkpoint(bool force) {
    flushRecording(); // recording.log holds every decision the checkpoint counts
    if (!session_->recording() || !executor_ || !setup_) return;
    if (!force && checkpointClock_.isValid() && checkpointClock_.elapsed() < kCheckpointIntervalMs)
        return;
    checkpointClock_.start();
    session_->postCheckpoint(session_->run(), session_->trial(), checkpointText(*executor_));
}

void EngineWorker::start() {
    if (state_ == EngineState::Running || latched_) return; // a latched E-STOP is released only
    if (state_ == EngineState::Paused) {
        record(sessionEvent(SessionEventType::Resumed, RunCause::OperatorPause, tr("resumed"))
                   .with("tick", executor_->ticks()));
    } else if (!beginRun()) {
        return;
    }
    beginRunning();
}

void EngineWorker::beginRunning() {
    abort_->store(false);
    restartClock();
    setState(EngineState::Running);
    setTicksPerSecond(ticksPerSecond_); // starts the timer at the rate's interval
    publish();
}

void EngineWorker::resumeSession(const QString& sessionDirectory) {
    if (active()) {
        emit errorOccurred(
            RunCause::Resume,
            tr("Cannot resume %1: a run is going; stop it first").arg(sessionDirectory));
        return;
    }
    // Everything is read and checked first (on the resume-reader thread); only then is legs.csv
    // cut and the recording continued.
    const bool reading = session_->readResume(
        sessionDirectory,
        [this, sessionDirectory](std::shared_ptr<SessionResume> resume, const QString& error) {
            finishResume(sessionDirectory, std::move(resume), error);
        });
    if (!reading)
        emit errorOccurred(RunCause::Resume,
                           tr("Cannot resume %1: a resume is being read").arg(sessionDirectory));
}

void EngineWorker::finishResume(const QString& sessionDirectory,
                                std::shared_ptr<SessionResume> resume, const QString& error) {
    if (!resume) {
        emit errorOccurred(RunCause::Resume, tr("Cannot resume: %1").arg(error));
        return;
    }
    if (active()) {
        emit errorOccurred(
            RunCause::Resume,
            tr("Cannot resume %1: a run is going; stop it first").arg(sessionDirectory));
        return;
    }
    const QString problem = session_->continueRun(
        *resume,
        sessionEvent(SessionEventType::SessionResumed, std::nullopt,
                     tr("run %1 resumed from its checkpoint at tick %2 (legs.csv keeps %3 rows)")
                         .arg(resume->run)
                         .arg(resume->executor->ticks())
                         .arg(resume->csvRows))
            .with("run", resume->run)
            .with("tick", resume->executor->ticks())
            .with("rows", resume->csvRows)
            .with("runner", "grid"));
    if (!problem.isEmpty()) {
        emit errorOccurred(RunCause::Resume, problem);
        return;
    }
    executor_ = std::move(resume->executor);
    changes_.clear();
    changes_.setReplay(resume->mazeChanges);
    // The world as the run has it (with the changes up to its checkpoint).
    setup_ = TrialSetup{executor_->maze(), resume->config, sessionDirectory};
    const int run = session_->run();
    attachExecutor();
    attachRecording(&resume->checkpointText);
    checkpointClock_.start();
    windowTicks_ = 0;
    windowPlanningSteps_ = 0;
    publishClock_.start();
    emit sessionResumed(*setup_, run, executor_->ticks());
    for (const LegRecord& leg : resume->keptLegs)
        if (leg.run == run) emit legEnded(leg); // the learning curves start where the run was
    emit runStarted(run, sessionDirectory);
    if (executor_->finished()) {
        record(sessionEvent(SessionEventType::Finished, RunCause::Finished,
                            tr("run %1 had finished: nothing to continue").arg(run))
                   .with("run", run));
        setState(EngineState::Finished);
        publish();
        return;
    }
    beginRunning();
}

void EngineWorker::pause() {
    if (state_ != EngineState::Running) return;
    timer_->stop();
    checkpoint(true);
    record(sessionEvent(SessionEventType::Paused, RunCause::OperatorPause,
                        tr("paused at tick %1").arg(executor_->ticks()))
               .with("tick", executor_->ticks()));
    setState(EngineState::Paused);
    publish();
}

void EngineWorker::step() {
    if (state_ == EngineState::Running || latched_) return;
    if (state_ != EngineState::Paused) {
        if (!beginRun()) return;
        setState(EngineState::Paused);
    }
    tickOnce();
    if (executor_->finished()) {
        checkpoint(true);
        recordFinished();
        setState(EngineState::Finished);
    }
    publish();
}

void EngineWorker::stop() {
    if (!active()) return;
    latched_ = false;
    timer_->stop();
    checkpoint(true);
    record(sessionEvent(SessionEventType::Stopped, RunCause::OperatorStop,
                        tr("stopped at tick %1").arg(executor_->ticks()))
               .with("tick", executor_->ticks()));
    setState(EngineState::Stopped);
    publish();
}

// The E-STOP latches (issue 27): a run going or paused is held, with its executor, until the
// operator releases it (releaseEmergencyStop: the run goes on from the tick it stood at) or stops
// it. Without a run it only says so.
void EngineWorker::emergencyStop() {
    timer_->stop();
    abort_->store(false);
    qCWarning(lcEngine) << "E-STOP";
    if (state_ == EngineState::EmergencyStopped) return; // latched already
    const bool holds = active();
    latched_ = holds;
    stateBeforeStop_ = state_;
    if (holds) {
        record(sessionEvent(SessionEventType::Paused, RunCause::EmergencyStop,
                            tr("E-STOP at tick %1: the run is held until the E-STOP is released")
                                .arg(executor_->ticks()))
                   .with("tick", executor_->ticks()));
    } else {
        record(sessionEvent(SessionEventType::Stopped, RunCause::EmergencyStop, tr("E-STOP")));
    }
    setState(EngineState::EmergencyStopped);
    emit emergencyStopped();
    if (holds) checkpoint(true); // after the stop is announced: a big checkpoint takes a while
    if (executor_) publish();
}

void EngineWorker::releaseEmergencyStop() {
    if (state_ != EngineState::EmergencyStopped) return;
    if (!latched_) { // nothing was held: back to what the window showed
        setState(stateBeforeStop_);
        if (executor_) publish();
        return;
    }
    latched_ = false;
    record(sessionEvent(SessionEventType::Resumed, RunCause::EmergencyStop,
                        tr("E-STOP released at tick %1: the run goes on").arg(executor_->ticks()))
               .with("tick", executor_->ticks()));
    if (executor_->finished()) {
        setState(EngineState::Finished);
        publish();
        return;
    }
    beginRunning();
}

void EngineWorker::changeMaze(const MazeChangeRequest& request) {
    if (!active() || !executor_) {
        emit mazeChangeRefused(tr("no run is going"), request.maze);
        return;
    }
    if (const QString why =
            checkRunChange(executor_->maze(), request.maze, robotCellsOf(*executor_, false));
        !why.isEmpty()) {
        emit mazeChangeRefused(why, executor_->maze());
        return;
    }
    changes_.request(request, slowestTrial(*executor_));
}

void EngineWorker::applyDueChanges() {
    const MazeChangeSchedule::Outcome done = changes_.applyDue(
        *executor_, false, [this](const Maze& next) { executor_->changeMaze(next); });
    if (!done.replayError.isEmpty()) emit errorOccurred(RunCause::Resume, done.replayError);
    if (!done.refused.isEmpty()) emit mazeChangeRefused(done.refused, executor_->maze());
    if (!done.applied) return;
    record(
        mazeChangedEvent(*done.applied, done.timing, QStringLiteral("tick"), executor_->ticks()));
    emit mazeChangeApplied(executor_->ticks(), mazeChangeText(*done.applied));
}

void EngineWorker::tickOnce() {
    applyDueChanges();
    int active = 0;
    for (const RobotRun& r : executor_->robots())
        active += r.finished ? 0 : 1;
    legEndedInTick_ = false;
    executor_->tick();
    if (recording_) recording_->betweenDecisions(*executor_);
    if (legEndedInTick_) checkpoint();
    ++ticksSinceClock_;
    ++windowTicks_;
    windowPlanningSteps_ +=
        static_cast<double>(active) * executor_->robots().front().agent.parameters().planningSteps;
}

void EngineWorker::onTimer() {
    if (state_ != EngineState::Running || abort_->load()) return;
    // Work in slices of at most ~12 ms so that queued commands (pause, E-STOP) are served promptly.
    QElapsedTimer slice;
    slice.start();
    const long due =
        ticksPerSecond_ > 0
            ? static_cast<long>(std::floor(clock_.elapsed() / 1000.0 * ticksPerSecond_)) + 1
            : std::numeric_limits<long>::max();
    while (ticksSinceClock_ < due && !executor_->finished() && !abort_->load() &&
           slice.elapsed() < 12)
        tickOnce();
    if (abort_->load()) return; // the E-STOP slot is queued right behind us
    if (executor_->finished()) {
        timer_->stop();
        checkpoint(true);
        recordFinished();
        setState(EngineState::Finished);
        publish();
        return;
    }
    if (publishClock_.elapsed() >= kPublishIntervalMs) publish();
}

void EngineWorker::attachRecording(const std::string* restored) {
    flushRecording(); // an earlier run's last records
    if (executor_) executor_->setObserver(nullptr);
    recording_.reset();
    if (!session_->recording() || !executor_ || !setup_) return;
    recording_ = std::make_unique<replay::RunRecording>(session_->run(), false,
                                                        recordingConfigJson(setup_->config));
    if (restored) recording_->restored(*executor_, *restored);
    executor_->setObserver(&recording_->observer());
}

void EngineWorker::flushRecording() {
    if (recording_ && !recording_->empty()) session_->recordDecisions(recording_->take());
}

void EngineWorker::publish() {
    if (!executor_) return;
    flushRecording();
    const double seconds = publishClock_.isValid() ? publishClock_.elapsed() / 1000.0 : 0.0;
    if (seconds > 0.2 || (seconds > 0 && state_ == EngineState::Running)) {
        ticksPerSecondMeasured_ = windowTicks_ / seconds;
        planningPerSecondMeasured_ = windowPlanningSteps_ / seconds;
    }
    if (state_ != EngineState::Running) ticksPerSecondMeasured_ = planningPerSecondMeasured_ = 0;
    windowTicks_ = 0;
    windowPlanningSteps_ = 0;
    publishClock_.start();

    // Copy-on-publish: the UI gets its own immutable copy and never touches the executor's tables.
    auto snap = std::make_shared<TeamSnapshot>();
    snap->maze = executor_->maze();
    snap->mode = setup_ ? setup_->config.mode : ExperimentMode::Cooperative;
    snap->state = state_;
    snap->run = session_->run();
    snap->tick = executor_->ticks();
    snap->ticksPerSecond = ticksPerSecondMeasured_;
    snap->planningStepsPerSecond = planningPerSecondMeasured_;
    const int cells = snap->maze.shape().cellCount();
    int id = 0;
    for (const RobotRun& run : executor_->robots()) {
        const DynaAgent& agent = run.agent;
        RobotSnapshot r;
        r.id = ++id;
        r.position = agent.position();
        r.home = agent.home();
        r.heading = headings_[static_cast<std::size_t>(id - 1)];
        r.leg = agent.leg();
        // A robot that has finished shows its last trial and no target.
        r.target = run.finished ? std::nullopt : agent.target();
        r.trial = std::min(run.trial, setup_ ? setup_->config.trials : run.trial);
        r.legSteps = run.legSteps;
        r.legDeadlocks = run.legDeadlocks;
        r.finished = run.finished;
        r.stepsPerSecond = run.finished ? 0.0 : ticksPerSecondMeasured_;
        r.arrows.resize(static_cast<std::size_t>(cells));
        r.knowledge.resize(static_cast<std::size_t>(cells));
        for (int i = 0; i < cells; ++i) {
            const std::optional<Action> a = agent.policy().arrow(i);
            r.arrows[static_cast<std::size_t>(i)] =
                a ? static_cast<std::int8_t>(index(*a)) : kNoArrow;
            r.knowledge[static_cast<std::size_t>(i)] =
                static_cast<std::uint8_t>(agent.model().knowledge(i));
        }
        r.knownGoal = agent.model().goal();
        r.evaluation[0] = agent.evaluation(Leg::Forward);
        r.evaluation[1] = agent.evaluation(Leg::Back);
        snap->robots.push_back(std::move(r));
    }
    emit snapshotReady(std::move(snap));
}

} // namespace coopdyna
