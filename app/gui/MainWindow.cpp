// The main window: its wiring to the run session (app/run/RunSession.h), the run commands and the
// operator view (state, faults, refusals). Menus, docks and toolbars: MainWindowBuild.cpp;
// click-to-calibrate: MainWindowCalibration.cpp; saved settings: MainWindowSettings.cpp; the
// Messages dock, Help, progress and the end-of-run summary: MainWindowHelp.cpp; the maze, its files
// and the questions before something is lost: MainWindowMaze.cpp.
#include "MainWindow.h"

#include "ArenaView.h"
#include "EmergencyStopKey.h"
#include "LearningCurvesView.h"
#include "NoticeBanner.h"
#include "RobotColours.h"
#include "RobotsTableModel.h"
#include "StationCameraPoseSource.h"
#include "StatusFields.h"
#include "TrialControlsPanel.h"
#include "WorldModelsPanel.h"
#include "files/ExperimentConfigJson.h"
#include "files/MazeFile.h"
#include "files/SessionRecorder.h"
#include "files/SessionResume.h"
#include "grid/MazeFormat.h"
#include "rig/RigConfigFile.h"
#include "vision/CalibrationFile.h"
#include "vision/RobotMarkerConfig.h"

#include <QAction>
#include <QActionGroup>
#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDesktopServices>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLoggingCategory>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QScrollArea>
#include <QSettings>
#include <QSpinBox>
#include <QStatusBar>
#include <QTableView>
#include <QTimer>
#include <QToolBar>
#include <QUndoStack>
#include <QUrl>
#include <QVBoxLayout>
#include <algorithm>

Q_LOGGING_CATEGORY(lcGui, "coopdyna.gui")

namespace coopdyna {

MainWindow::MainWindow(const GuiOptions& options, const Maze& maze, const QString& mazePath,
                       QWidget* parent)
    : QMainWindow(parent), options_(options) {
    setWindowIcon(QIcon(QStringLiteral(":/coopdyna/icons/coopdyna.svg")));
    document_.reset(maze, mazePath);
    sessionDirectory_ =
        options_.recordDir.isEmpty() ? SessionRecorder::defaultDirectory() : options_.recordDir;

    // The rig: simulated by default, the camera and the serial radio with --rig hardware.
    QStringList setupProblems;
    RigBackendSettings rigSettings;
    rigSettings.hardware = options_.rig == QLatin1String("hardware");
    rigSettings.camera = options_.camera;
    rigSettings.serial = options_.serial;
    if (options_.timeScale) rigSettings.timeScale = *options_.timeScale;
    if (!options_.robotsConfig.isEmpty()) {
        const rig::RobotsFileLoad load = rig::loadRobotsFile(options_.robotsConfig);
        if (load.config) rigSettings.robots = *load.config;
        if (load.markers) rigSettings.markers = *load.markers;
        if (!load.error.isEmpty()) setupProblems << load.error;
    }
    session_ = RunSession::forStation(rigSettings);

    auto* central = new QWidget;
    auto* layout = new QVBoxLayout(central);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->setSpacing(0);
    banner_ = new NoticeBanner;
    arena_ = new ArenaView;
    layout->addWidget(banner_);
    calibrationBar_ = new QWidget;
    calibrationBar_->setObjectName(QStringLiteral("calibration-bar"));
    calibrationBar_->setStyleSheet(QStringLiteral("#calibration-bar { background: #e3f2fd; }"));
    {
        auto* bar = new QHBoxLayout(calibrationBar_);
        bar->setContentsMargins(8, 4, 8, 4);
        // Three lines, always (the prompt, what the fit knows, the residuals): the bar keeps its
        // height between clicks, so the camera image under it does not move.
        calibrationInfo_ = new QLabel;
        calibrationInfo_->setObjectName(QStringLiteral("calibration-info"));
        calibrationInfo_->setTextFormat(Qt::PlainText);
        calibrationInfo_->setAlignment(Qt::AlignLeft | Qt::AlignVCenter);
        calibrationInfo_->setFixedHeight(calibrationInfo_->fontMetrics().lineSpacing() * 3 + 4);
        calibrationInfo_->setMinimumWidth(0);
        calibrationInfo_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
        auto* redo = new QPushButton(tr("Redo last point"));
        auto* restart = new QPushButton(tr("Start over"));
        auto* accept = new QPushButton(tr("Accept"));
        auto* cancel = new QPushButton(tr("Cancel"));
        redo->setObjectName(QStringLiteral("calibration-redo"));
        restart->setObjectName(QStringLiteral("calibration-restart"));
        accept->setObjectName(QStringLiteral("calibration-accept"));
        redo->setToolTip(tr("Take back the last point and click it again; the others stay"));
        restart->setToolTip(tr("Forget every point and click the four corners again"));
        bar->addWidget(calibrationInfo_, 1);
        for (QPushButton* b : {redo, restart, accept, cancel})
            bar->addWidget(b);
        connect(redo, &QPushButton::clicked, this, [this] {
            if (calibrating_) calibrating_->undoLast();
            updateCalibrationOverlay();
        });
        connect(restart, &QPushButton::clicked, this, [this] {
            if (calibrating_) calibrating_->restart();
            updateCalibrationOverlay();
        });
        connect(accept, &QPushButton::clicked, this, &MainWindow::acceptCalibration);
        connect(cancel, &QPushButton::clicked, this, &MainWindow::cancelCalibration);
    }
    calibrationBar_->hide();
    layout->addWidget(calibrationBar_);
    layout->addWidget(arena_, 1);
    setCentralWidget(central);

    controls_ = new TrialControlsPanel;
    models_ = new WorldModelsPanel;
    curves_ = new LearningCurvesView;
    robotsModel_ = new RobotsTableModel(this);

    buildActions();
    buildDocks();
    buildToolBars();
    buildStatusBar();

    connect(&document_, &MazeDocument::mazeChanged, this, &MainWindow::onMazeChanged);
    connect(&document_, &MazeDocument::pathChanged, this, &MainWindow::updateTitle);
    connect(document_.undoStack(), &QUndoStack::cleanChanged, this, &MainWindow::updateTitle);
    connect(arena_, &ArenaView::strokeStarted, &document_, &MazeDocument::beginStroke);
    connect(arena_, &ArenaView::cellPainted, &document_, &MazeDocument::paintCell);
    connect(arena_, &ArenaView::strokeFinished, &document_, &MazeDocument::endStroke);
    connect(arena_, &ArenaView::goalPicked, &document_, &MazeDocument::setGoal);
    connect(arena_, &ArenaView::homePicked, &document_, &MazeDocument::setHome);
    connect(arena_, &ArenaView::hoveredCell, this, [this](std::optional<Cell> c) {
        status_->setCell(c ? tr("cell (%1, %2)").arg(c->row).arg(c->col) : QString());
    });
    connect(&document_, &MazeDocument::editRefused, this,
            [this](const QString& why) { refuse(WindowCause::RefusedEdit, why); });
    // A whole edit (a stroke's end, a goal, an undo or redo) during a run goes to the runner.
    connect(document_.undoStack(), &QUndoStack::indexChanged, this, [this] {
        if (document_.runGoing()) sendMazeChange();
    });
    RunSession* session = session_.get();
    connect(session, &RunSession::mazeChangeRefused, this, &MainWindow::onMazeChangeRefused);
    connect(session, &RunSession::mazeChangeApplied, this,
            [this](long point, const QString& t, const QString& pointName) {
                onMazeChangeApplied(QStringLiteral("%1 %2").arg(pointName).arg(point), t);
            });
    connect(arena_, &ArenaView::editRefused, this, [this] {
        refuse(WindowCause::RefusedEdit,
               tr("Cannot edit the maze while a run is going: stop it (F8) first"));
    });

    connect(controls_, &TrialControlsPanel::startClicked, this, &MainWindow::startOrResume);
    connect(controls_, &TrialControlsPanel::pauseClicked, this, &MainWindow::pause);
    connect(controls_, &TrialControlsPanel::stopClicked, this, &MainWindow::stop);
    connect(controls_, &TrialControlsPanel::emergencyStopClicked, this, &MainWindow::emergencyStop);
    connect(controls_, &TrialControlsPanel::releaseClicked, this,
            &MainWindow::releaseEmergencyStop);
    connect(controls_, &TrialControlsPanel::stepClicked, this, [this] {
        if (state_ != EngineState::Paused) {
            if (state_ != EngineState::Running && !confirmRunLoss(RunLoss::NewStart)) return;
            session_->prepare(RigSetup{
                TrialSetup{document_.maze(), controls_->config(), sessionDirectory_}, {}, {}});
        }
        session_->step();
    });
    connect(controls_, &TrialControlsPanel::speedChanged, this, [this](double ticksPerSecond) {
        if (session_->traits().speed == BackendTraits::Speed::TicksPerSecond)
            session_->setSpeed(ticksPerSecond);
    });
    connect(controls_, &TrialControlsPanel::robotsChanged, this, [this](int n) {
        updateFocusChoices(n);
        onMazeChanged();
    });

    connect(session, &RunSession::stateChanged, this, &MainWindow::onStateChanged);
    connect(session, &RunSession::snapshotReady, this, &MainWindow::onSnapshot);
    connect(session, &RunSession::legEnded, this, [this](const LegRecord& leg) {
        curves_->addLeg(leg);
        noteLeg(leg);
    });
    connect(session, &RunSession::errorOccurred, this, &MainWindow::reportCause);
    connect(session, &RunSession::causeCleared, this, &MainWindow::clearCause);
    auto started = [this](int run, const QString& dir) {
        clearCause(RunCause::Setup);
        learned_.reset(); // a new run: the old picture is the session folder's now
        banner_->clearCause(WindowCause::LearnedKept);
        beginRunRecord(run, controls_->config());
        stopCause_.reset();
        // A resumed run starts too: the resume's message (below) says more, and stays.
        if (std::exchange(resumedRun_, std::nullopt) == run) return;
        statusBar()->showMessage(dir.isEmpty()
                                     ? tr("Run %1 started").arg(run)
                                     : tr("Run %1 started; recording into %2").arg(run).arg(dir),
                                 8000);
    };
    connect(session, &RunSession::runStarted, this, started);
    // A resumed run (docs/gui.md): the window shows the runner that recorded it (the session
    // selected it), the session's maze and settings, and records later runs into the same folder.
    connect(session, &RunSession::sessionResumed, this,
            [this](const TrialSetup& setup, int run, long point, int backend) {
                beginRunRecord(run, setup.config);
                resumedRun_ = run;
                const BackendTraits traits = session_->backend(backend).traits();
                controls_->setRunner(TrialControlsPanel::Runner(backend));
                document_.reset(setup.maze, QString());
                controls_->setConfig(setup.config);
                setSessionDirectory(setup.recordDirectory);
                curves_->clear();
                curves_->setReferenceMaze(setup.maze, setup.config.robots);
                lastRunSignature_ = runSignature(setup);
                clearCause(RunCause::Resume);
                statusBar()->showMessage(
                    tr("Resumed run %1 of %2 on the %3 at %4 %5")
                        .arg(run)
                        .arg(setup.recordDirectory, traits.title, traits.pointName)
                        .arg(point),
                    8000);
                updateTitle();
            });
    connect(session, &RunSession::frameReady, this, [this](const QImage& frame, bool shown) {
        lastFrame_ = frame;
        if (shown) status_->frameArrived();
        if (shown || calibrating_) arena_->setCameraFrame(frame);
    });
    connect(controls_, &TrialControlsPanel::acceptTrackedClicked, this,
            &MainWindow::acceptTrackedCells);
    connect(session, &RunSession::placementAccepted, this, [this](const QStringList& moved) {
        const QString message =
            tr("The agents go on from where the camera sees the robots%1")
                .arg(moved.isEmpty() ? QString() : QStringLiteral(": ") + moved.join("; "));
        statusBar()->showMessage(message, 8000);
        logMessage(message);
    });
    connect(arena_, &ArenaView::imagePointClicked, this, &MainWindow::onCalibrationClick);
    connect(controls_, &TrialControlsPanel::rigTimeScaleChanged, this, [this](double scale) {
        if (session_->traits().speed == BackendTraits::Speed::TimeScale) session_->setSpeed(scale);
    });
    connect(controls_, &TrialControlsPanel::runnerChanged, this, [this] {
        session_->select(static_cast<int>(controls_->runner())); // says its state
        arena_->setCameraFrame(session_->traits().camera ? lastFrame_ : QImage());
        arena_->setTeam(nullptr);
        robotsModel_->setTeam(nullptr);
        showFaults({});
        updateRunnerLabel();
        applySpeed();
        prepareRig();
    });

    // E-STOP: F12 wherever the focus is (an application-wide event filter: an open menu or a
    // dialog cannot swallow it), Esc when no menu, dialog or editor takes it, and the buttons.
    escape_ = new EmergencyStopKey(this);
    controls_->emergencyStopButton()->setToolTip(EmergencyStopKey::keysTip());
    connect(escape_, &EmergencyStopKey::triggered, this, &MainWindow::emergencyStop);

    restoreSettings();
    {
        const BackendTraits rig = session_->backend(int(TrialControlsPanel::Runner::Rig)).traits();
        controls_->setRigLabel(tr("rig (%1)").arg(rig.title.section(' ', 0, 0)));
        controls_->setRigRealTime(rig.speed == BackendTraits::Speed::RealTime);
    }
    controls_->setRunner(options_.grid ? TrialControlsPanel::Runner::Grid
                                       : TrialControlsPanel::Runner::Rig);
    session_->select(static_cast<int>(controls_->runner()));
    adjustRestoredSettings();
    // A maze given on the command line is opened: its homes set the number of robots.
    if (!options_.maze.isEmpty() && options_.resume.isEmpty()) followMazeHomes();
    if (options_.timeScale) controls_->setRigTimeScale(*options_.timeScale);
    for (int b = 0; b < session_->backendCount(); ++b)
        if (session_->backend(b).traits().speed == BackendTraits::Speed::TimeScale)
            session_->backend(b).setSpeed(controls_->rigTimeScale());
    if (!options_.calibration.isEmpty()) loadCalibration(options_.calibration);
    if (options_.speed) controls_->setTicksPerSecond(*options_.speed);
    for (int b = 0; b < session_->backendCount(); ++b)
        if (session_->backend(b).traits().speed == BackendTraits::Speed::TicksPerSecond)
            session_->backend(b).setSpeed(controls_->ticksPerSecond());
    updateFocusChoices(controls_->config().robots);
    onMazeChanged();
    updateTitle();

    models_->setTeam(nullptr);
    updateRunnerLabel();
    for (const QString& problem : setupProblems)
        reportError(WindowCause::RobotsConfig, problem);
    applyCalibration();
    prepareRig();
    // The keyboard starts on the arena, not on the first spin box of the settings (which would take
    // Esc as an editor's).
    arena_->setFocus();
    if (!options_.resume.isEmpty())
        QTimer::singleShot(0, this, [this] { resumeSession(options_.resume); });
    if (options_.calibrate) {
        // Waits for the first camera frame, then opens the mode (and clicks the demo corners).
        auto* wait = new QTimer(this);
        wait->setInterval(100);
        connect(wait, &QTimer::timeout, this, [this, wait] {
            if (lastFrame_.isNull()) return;
            wait->deleteLater();
            beginCalibration();
            if (!calibrating_) return;
            const PlaneHomography truth = stationCameraHomography(document_.maze());
            const auto corners = mazeOuterCornersGround(document_.maze());
            for (int i = 0; i < options_.calibrateDemoClicks; ++i)
                if (const auto px = truth.toImage(corners[static_cast<std::size_t>(i)]))
                    onCalibrationClick(QPointF(px->x(), px->y()));
        });
        wait->start();
    }
}

// The speed box of the backend that runs (ticks per second, or its clock's time scale).
void MainWindow::applySpeed() {
    switch (session_->traits().speed) {
    case BackendTraits::Speed::TicksPerSecond:
        session_->setSpeed(controls_->ticksPerSecond());
        break;
    case BackendTraits::Speed::TimeScale:
        session_->setSpeed(controls_->rigTimeScale());
        break;
    case BackendTraits::Speed::RealTime:
        break;
    }
}

void MainWindow::refuse(WindowCause what, const QString& message) {
    reportError(what, message);
}

void MainWindow::updateRunnerLabel() {
    const BackendTraits traits = session_->traits();
    status_->setRunner(traits.camera, traits.title, traits.devices);
}

void MainWindow::updateStateLabel() {
    status_->setState(runStateText(state_, stopCause_, faults_));
}

// The rig's faults from the snapshots: one banner line per fault while it holds (each is cleared
// when it does not), the state label names them all. The camera's own line comes from the camera
// (it matters before a run too) and is not cleared here.
void MainWindow::showFaults(const std::vector<RunCauseNotice>& faults) {
    faults_ = faults;
    for (const RunCause c : {RunCause::LinkLost, RunCause::TrackingLost, RunCause::Placement}) {
        const auto it = std::find_if(faults.begin(), faults.end(),
                                     [c](const RunCauseNotice& f) { return f.cause == c; });
        if (it == faults.end())
            clearCause(c);
        else
            banner_->report(c, runCauseMessage(*it));
    }
    updateStateLabel();
}

// The camera shows the arena before a run: the robots stand at the homes of the maze being edited.
void MainWindow::prepareRig() {
    const RunBackend* camera = session_ ? session_->camera() : nullptr;
    if (!camera || camera->runGoing()) return;
    ExperimentConfig config = controls_->config();
    // More robots than the rig has markers for: the rig cannot show or run them (the grid can).
    if (config.robots > camera->traits().maxRobots) {
        if (config.robots > session_->traits().maxRobots)
            reportError(WindowCause::RigMarkers, rigMarkersProblem(config.robots));
        else
            banner_->clearCause(WindowCause::RigMarkers);
        return;
    }
    banner_->clearCause(WindowCause::RigMarkers);
    if (config.mode == ExperimentMode::Dyna)
        config.mode = ExperimentMode::Symmetric; // preview only
    if (!checkTrialSetup(document_.maze(), config).isEmpty()) return;
    RigSetup setup{TrialSetup{document_.maze(), config, sessionDirectory_},
                   calibration_ ? std::optional<CameraGroundMap>(calibration_->groundMap())
                                : std::nullopt,
                   {}};
    session_->preview(setup);
}

MainWindow::~MainWindow() {
    // The document's undo stack clears itself as it goes (indexChanged): not a maze edit to send
    // to a run from a window half gone.
    document_.undoStack()->disconnect(this);
    document_.disconnect(this);
}

QString MainWindow::runSignature(const TrialSetup& setup) const {
    QJsonObject signature = experimentConfigJson(setup.config);
    signature.remove("seed");
    return QString::fromUtf8(QJsonDocument(signature).toJson(QJsonDocument::Compact)) +
           QString::fromStdString(formatMaze(setup.maze));
}

void MainWindow::reportError(const NoticeKey& cause, const QString& message) {
    qCWarning(lcGui).noquote() << noticeKeyName(cause) << message;
    logMessage(message);
    if (!banner_->report(cause, message)) statusBar()->showMessage(message, 6000);
}

void MainWindow::reportCause(RunCause cause, const QString& message) {
    if (cause == RunCause::Recording) recordingFailed_ = true;
    if (cause == RunCause::CameraGone) arena_->setCameraLive(false, message);
    reportError(cause, message);
}

void MainWindow::clearCause(RunCause cause) {
    if (cause == RunCause::CameraGone) arena_->setCameraLive(true);
    banner_->clearCause(cause);
}

void MainWindow::onStateChanged(EngineState state) {
    state_ = state;
    latched_ = state == EngineState::EmergencyStopped && session_->emergencyStopLatched();
    // A run held by a latched E-STOP is a run: its settings stay locked, Stop ends it.
    const bool active = state == EngineState::Running || state == EngineState::Paused || latched_;
    // While a run goes the operator may still change the world (issue 29): obstacles and the
    // goal, each edit (and its undo or redo) checked where the team stands, then sent to the
    // runner; the size, cell side, name and homes wait for the run to stop.
    document_.setRunGoing(active, [this](const Maze& after) { return runChangeRefusal(after); });
    arena_->setEditingEnabled(true);
    for (QAction* a : editActions_) {
        // The obstacle, erase and goal tools stay: the world may change during a run.
        const bool runTool =
            tools_->actions().contains(a) && MazeTool(a->data().toInt()) != MazeTool::Home;
        a->setEnabled(!active || runTool);
    }
    for (QWidget* w : editWidgets_)
        w->setEnabled(!active);
    controls_->setEngineState(state, latched_);
    if (releaseAction_) releaseAction_->setEnabled(latched_);
    for (QAction* a : tools_->actions()) {
        const auto tool = MazeTool(a->data().toInt());
        const bool runEdit = tool != MazeTool::Home; // obstacles, erasing, the goal
        a->setToolTip(
            !active || tool == MazeTool::None ? a->statusTip()
            : runEdit
                ? tr("%1 — during a run: takes effect %2")
                      .arg(a->statusTip(), changeTiming_ == MazeChangeTiming::NextDecision
                                               ? tr("at the next decision")
                                               : tr("when the team begins its next trial"))
                : tr("%1 — locked while a run is going: stop it (F8) first").arg(a->statusTip()));
    }
    // A refusal is about the state it was made in; E-STOP and operator pauses/stops say why in the
    // state label.
    banner_->clearRefusals();
    if (state != EngineState::Running) showFaults({});
    if (state == EngineState::Running) stopCause_.reset();
    // A run starts with Esc as E-STOP: the keyboard leaves a settings editor for the arena (an
    // editor keeps Esc for itself; EmergencyStopKey).
    if (state == EngineState::Running && EmergencyStopKey::editorHasFocus()) arena_->setFocus();
    updateStateLabel();
    // The end of a run: what it did, in the banner (until the next run), the log and the bar.
    // A latched E-STOP holds the run: it has not ended (Stop after it does).
    if (!runSummarized_ && (state == EngineState::Finished || state == EngineState::Stopped ||
                            (state == EngineState::EmergencyStopped && !latched_))) {
        runSummarized_ = true;
        const QString summary = runSummary(state);
        banner_->report(WindowCause::RunSummary, summary);
        logMessage(summary);
    }
    // A stopped rig run's robots are stopped (issue 27: the table kept the last drive command and
    // pose rate for good): its last picture, with every robot at stop and no rates.
    if ((state == EngineState::Stopped || state == EngineState::Finished) && arena_->team() &&
        arena_->team()->rig && arena_->team()->state != state) {
        auto stopped = std::make_shared<TeamSnapshot>(*arena_->team());
        stopped->state = state;
        stopped->controlRate = stopped->ticksPerSecond = stopped->planningStepsPerSecond = 0;
        for (RobotSnapshot& r : stopped->robots) {
            r.lastCommand = "stop";
            r.posesPerSecond.reset();
            r.planningPerSecond.reset();
            r.stepsPerSecond = 0;
            r.drivingTo.reset();
        }
        arena_->setTeam(stopped);
        robotsModel_->setTeam(stopped);
        models_->setTeam(stopped);
    }
    if (!active) onMazeChanged();
}

void MainWindow::onSnapshot(TeamSnapshotPtr snapshot) {
    if (!snapshot) return;
    status_->showSnapshot(*snapshot);
    updateProgress(*snapshot);
    if (snapshot->rig && state_ == EngineState::Running) showFaults(snapshot->faults);
    const bool n = !arena_->team() || arena_->team()->robots.size() != snapshot->robots.size();
    arena_->setTeam(snapshot);
    if (n) applyFocus();
    models_->setTeam(snapshot);
    robotsModel_->setTeam(snapshot);
    controls_->setPlacementHeld(snapshot->rig && state_ == EngineState::Running &&
                                snapshot->holds(RunCause::Placement));
}

} // namespace coopdyna
