#include "MainWindow.h"

#include "ArenaView.h"
#include "LearningCurvesView.h"
#include "NoticeBanner.h"
#include "RobotColours.h"
#include "RobotsTableModel.h"
#include "SessionRecorder.h"
#include "SessionResume.h"
#include "StationCameraPoseSource.h"
#include "StatusRateText.h"
#include "TrialControlsPanel.h"
#include "WorldModelsPanel.h"
#include "files/MazeFile.h"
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
#include <QSettings>
#include <QShortcut>
#include <QSpinBox>
#include <QStatusBar>
#include <QTableView>
#include <QTimer>
#include <QToolBar>
#include <QUndoStack>
#include <QUrl>
#include <QVBoxLayout>

Q_LOGGING_CATEGORY(lcGui, "coopdyna.gui")

namespace coopdyna {

namespace {

QLabel* statusField(const QString& text, const QString& tip) {
    auto* l = new QLabel(text);
    l->setToolTip(tip);
    l->setContentsMargins(6, 0, 6, 0);
    return l;
}

// The trial settings saved by saveSettings(); what is missing or out of range keeps its default.
ExperimentConfig configFromJson(const QJsonObject& json) {
    ExperimentConfig c;
    if (const auto mode = modeFromName(json.value("mode").toString().toStdString())) c.mode = *mode;
    if (const auto rule = deadlockRuleFromName(json.value("deadlock").toString().toStdString()))
        c.deadlock = *rule;
    c.robots = json.value("robots").toInt(c.robots);
    c.trials = json.value("trials").toInt(c.trials);
    if (const auto planner = plannerFromName(json.value("planner").toString().toStdString()))
        c.params.planner = *planner;
    c.params.alpha = json.value("alpha").toDouble(c.params.alpha);
    c.params.beta = json.value("beta").toDouble(c.params.beta);
    c.params.gamma = json.value("gamma").toDouble(c.params.gamma);
    c.params.autoGamma = json.value("gamma_auto").toBool(!json.contains("gamma"));
    c.params.planningSteps = json.value("planning_steps").toInt(c.params.planningSteps);
    c.params.stepCost = json.value("step_cost").toDouble(c.params.stepCost);
    c.loss = json.value("loss").toDouble(c.loss);
    c.noise = json.value("noise").toDouble(c.noise);
    c.seed = json.value("seed").toString().toULongLong(nullptr);
    if (c.seed == 0 && json.value("seed").toString() != QLatin1String("0"))
        c.seed = ExperimentConfig{}.seed;
    c.maxSteps = json.value("max_steps").toInt(c.maxSteps);
    if (validate(c)) return ExperimentConfig{};
    return c;
}

} // namespace

MainWindow::MainWindow(const GuiOptions& options, const Maze& maze, const QString& mazePath,
                       QWidget* parent)
    : QMainWindow(parent), options_(options) {
    setWindowIcon(QIcon(QStringLiteral(":/coopdyna/icons/coopdyna.svg")));
    document_.reset(maze, mazePath);
    sessionDirectory_ =
        options_.recordDir.isEmpty() ? SessionRecorder::defaultDirectory() : options_.recordDir;

    // The rig: simulated by default, the camera and the serial radio with --rig hardware.
    QStringList setupProblems;
    RigEngineSettings rigSettings;
    rigSettings.hardware = options_.rig == QLatin1String("hardware");
    rigSettings.camera = options_.camera;
    rigSettings.serial = options_.serial;
    if (options_.timeScale) rigSettings.timeScale = *options_.timeScale;
    if (!options_.robotsConfig.isEmpty()) {
        const rig::RobotsConfigLoad load = rig::loadRobotsConfig(options_.robotsConfig);
        if (load.config)
            rigSettings.robots = *load.config;
        else
            setupProblems << load.error;
        QFile file(options_.robotsConfig);
        if (file.open(QIODevice::ReadOnly) &&
            QJsonDocument::fromJson(file.readAll()).object().contains("robots")) {
            const RobotConfigLoad m = loadRobotMarkerConfig(options_.robotsConfig);
            if (m.config)
                rigSettings.markers = *m.config;
            else
                setupProblems << QString::fromStdString(m.error);
        }
    }
    rig_ = std::make_unique<RigEngine>(rigSettings);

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
        calibrationInfo_ = new QLabel;
        calibrationInfo_->setWordWrap(true);
        auto* undoPoint = new QPushButton(tr("Undo point"));
        auto* redo = new QPushButton(tr("Redo"));
        auto* accept = new QPushButton(tr("Accept"));
        auto* cancel = new QPushButton(tr("Cancel"));
        accept->setObjectName(QStringLiteral("calibration-accept"));
        redo->setToolTip(tr("Forget the points and click the four corners again"));
        bar->addWidget(calibrationInfo_, 1);
        for (QPushButton* b : {undoPoint, redo, accept, cancel})
            bar->addWidget(b);
        connect(undoPoint, &QPushButton::clicked, this, [this] {
            if (calibrating_) calibrating_->undoLast();
            updateCalibrationOverlay();
        });
        connect(redo, &QPushButton::clicked, this, [this] {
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
        cellLabel_->setText(c ? tr("cell (%1, %2)").arg(c->row).arg(c->col) : QString());
    });

    connect(controls_, &TrialControlsPanel::startClicked, this, &MainWindow::startOrResume);
    connect(controls_, &TrialControlsPanel::pauseClicked, this, &MainWindow::pause);
    connect(controls_, &TrialControlsPanel::stopClicked, this, &MainWindow::stop);
    connect(controls_, &TrialControlsPanel::emergencyStopClicked, this, &MainWindow::emergencyStop);
    connect(controls_, &TrialControlsPanel::stepClicked, this, [this] {
        if (state_ != EngineState::Paused) {
            const TrialSetup setup{document_.maze(), controls_->config(), sessionDirectory_};
            engine_.setSetup(setup);
        }
        engine_.step();
    });
    connect(controls_, &TrialControlsPanel::speedChanged, &engine_,
            &TrialEngine::setTicksPerSecond);
    connect(controls_, &TrialControlsPanel::robotsChanged, this, [this](int n) {
        updateFocusChoices(n);
        onMazeChanged();
    });

    connect(&engine_, &TrialEngine::stateChanged, this,
            [this](EngineState s) { dispatchState(s, false); });
    connect(&engine_, &TrialEngine::snapshotReady, this, [this](TeamSnapshotPtr s) {
        if (!onRig()) onSnapshot(std::move(s));
    });
    connect(&engine_, &TrialEngine::legEnded, this, [this](const LegRecord& leg) {
        if (!onRig()) curves_->addLeg(leg);
    });
    connect(&engine_, &TrialEngine::errorOccurred, this, &MainWindow::reportError);
    auto started = [this](int run, const QString& dir) {
        banner_->clearCause(QStringLiteral("setup"));
        statusBar()->showMessage(dir.isEmpty()
                                     ? tr("Run %1 started").arg(run)
                                     : tr("Run %1 started; recording into %2").arg(run).arg(dir),
                                 8000);
    };
    connect(&engine_, &TrialEngine::runStarted, this, started);
    // A resumed run (docs/gui.md): the window shows the runner that recorded it, the session's maze
    // and settings, and records later runs into the same folder.
    auto adoptResumed = [this](const TrialSetup& setup, TrialControlsPanel::Runner runner,
                               const QString& message) {
        controls_->setRunner(runner);
        document_.reset(setup.maze, QString());
        controls_->setConfig(setup.config);
        sessionDirectory_ = setup.recordDirectory;
        curves_->clear();
        lastRunSignature_ = runSignature(setup);
        banner_->clearCause(QStringLiteral("resume"));
        statusBar()->showMessage(message, 8000);
        updateTitle();
    };
    connect(&engine_, &TrialEngine::sessionResumed, this,
            [this, adoptResumed](const TrialSetup& setup, int run, long tick) {
                adoptResumed(setup, TrialControlsPanel::Runner::Grid,
                             tr("Resumed run %1 of %2 at tick %3")
                                 .arg(run)
                                 .arg(setup.recordDirectory)
                                 .arg(tick));
            });

    RigEngine* rig = rig_.get();
    connect(rig, &RigEngine::stateChanged, this, [this](EngineState s) { dispatchState(s, true); });
    connect(rig, &RigEngine::snapshotReady, this, [this](TeamSnapshotPtr s) {
        if (onRig()) onSnapshot(std::move(s));
    });
    connect(rig, &RigEngine::frameReady, this, [this](const QImage& frame) {
        lastFrame_ = frame;
        if (onRig() || calibrating_) arena_->setCameraFrame(frame);
    });
    connect(rig, &RigEngine::legEnded, this, [this](const LegRecord& leg) {
        if (onRig()) curves_->addLeg(leg);
    });
    connect(rig, &RigEngine::errorOccurred, this, &MainWindow::reportError);
    connect(rig, &RigEngine::causeCleared, banner_, &NoticeBanner::clearCause);
    connect(rig, &RigEngine::runStarted, this, started);
    // A rig session resumes on the rig (docs/rig.md, "Resuming a rig session").
    connect(rig, &RigEngine::sessionResumed, this,
            [this, adoptResumed](const TrialSetup& setup, int run, long tick) {
                adoptResumed(setup, TrialControlsPanel::Runner::Rig,
                             tr("Resumed run %1 of %2 on the rig at decision %3")
                                 .arg(run)
                                 .arg(setup.recordDirectory)
                                 .arg(tick));
            });
    connect(arena_, &ArenaView::imagePointClicked, this, &MainWindow::onCalibrationClick);
    connect(controls_, &TrialControlsPanel::rigTimeScaleChanged, rig, &RigEngine::setTimeScale);
    connect(controls_, &TrialControlsPanel::runnerChanged, this, [this] {
        arena_->setCameraFrame(onRig() ? lastFrame_ : QImage());
        arena_->setTeam(nullptr);
        robotsModel_->setTeam(nullptr);
        dispatchState(onRig() ? rig_->state() : engine_.state(), onRig());
    });

    // E-STOP: Esc anywhere in the application, and the button.
    auto* esc = new QShortcut(QKeySequence(Qt::Key_Escape), this);
    esc->setContext(Qt::ApplicationShortcut);
    connect(esc, &QShortcut::activated, this, &MainWindow::emergencyStop);

    restoreSettings();
    controls_->setRigLabel(rig_->hardware() ? tr("rig (hardware)") : tr("rig (simulated)"));
    controls_->setRunner(options_.grid ? TrialControlsPanel::Runner::Grid
                                       : TrialControlsPanel::Runner::Rig);
    if (options_.timeScale) controls_->setRigTimeScale(*options_.timeScale);
    rig_->setTimeScale(controls_->rigTimeScale());
    if (!options_.calibration.isEmpty()) loadCalibration(options_.calibration);
    if (options_.speed) controls_->setTicksPerSecond(*options_.speed);
    engine_.setTicksPerSecond(controls_->ticksPerSecond());
    updateFocusChoices(controls_->config().robots);
    onMazeChanged();
    updateTitle();

    models_->setTeam(nullptr);
    rigLabel_->setText(
        rig_->hardware()
            ? tr("hardware rig: camera %1, radio %2").arg(options_.camera, options_.serial)
            : tr("simulated rig"));
    for (const QString& problem : setupProblems)
        reportError(QStringLiteral("robots-config"), problem);
    applyCalibration();
    prepareRig();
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

bool MainWindow::onRig() const {
    return controls_->runner() == TrialControlsPanel::Runner::Rig;
}

void MainWindow::dispatchState(EngineState state, bool fromRig) {
    if (fromRig == onRig()) onStateChanged(state);
}

void MainWindow::pause() {
    if (onRig())
        rig_->pause();
    else
        engine_.pause();
}

void MainWindow::stop() {
    if (onRig())
        rig_->stop();
    else
        engine_.stop();
}

// The camera shows the arena before a run: the robots stand at the homes of the maze being edited.
void MainWindow::prepareRig() {
    if (!rig_ || rig_->state() == EngineState::Running || rig_->state() == EngineState::Paused)
        return;
    ExperimentConfig config = controls_->config();
    if (config.mode == ExperimentMode::Dyna)
        config.mode = ExperimentMode::Symmetric; // preview only
    if (!checkTrialSetup(document_.maze(), config).isEmpty()) return;
    RigSetup setup{TrialSetup{document_.maze(), config, sessionDirectory_},
                   calibration_ ? std::optional<PlaneHomography>(calibration_->homography)
                                : std::nullopt,
                   {}};
    rig_->prepare(setup);
}

PlaneHomography MainWindow::overlayHomography() const {
    if (calibration_) return calibration_->homography;
    return stationCameraHomography(document_.maze());
}

void MainWindow::applyCalibration() {
    if (calibration_ || !rig_->hardware())
        arena_->setHomography(overlayHomography());
    else
        arena_->clearHomography();
    if (calibration_) rig_->setCalibration(calibration_->homography);
    cameraLabel_->setToolTip(
        calibration_
            ? tr("Camera frame rate; calibration RMS %1 px").arg(calibration_->rmsPx, 0, 'f', 2)
            : tr("Camera frame rate; calibration: the simulated camera's own"));
}

void MainWindow::loadCalibration(const QString& path) {
    const CalibrationLoad load = loadCalibrationFile(path);
    if (!load.calibration) {
        reportError(QStringLiteral("calibration-file"), QString::fromStdString(load.error));
        return;
    }
    banner_->clearCause(QStringLiteral("calibration-file"));
    calibration_ = *load.calibration;
    calibratedShape_ = document_.maze().shape();
    calibratedCellSide_ = document_.maze().cellSide();
    applyCalibration();
}

void MainWindow::beginCalibration() {
    if (lastFrame_.isNull()) {
        reportError(QStringLiteral("calibration"), tr("Cannot calibrate: no camera image yet"));
        return;
    }
    const EngineState s = rig_->state();
    if (s == EngineState::Running || s == EngineState::Paused) {
        reportError(QStringLiteral("calibration"),
                    tr("Cannot calibrate while a trial runs on the rig: stop it first"));
        return;
    }
    banner_->clearCause(QStringLiteral("calibration"));
    std::optional<PlaneHomography> previous;
    if (calibration_ || !rig_->hardware()) previous = overlayHomography();
    calibrating_ = std::make_unique<CalibrationSession>(document_.maze(), lastFrame_.width(),
                                                        lastFrame_.height(), previous);
    arena_->setCameraFrame(lastFrame_);
    calibrationBar_->show();
    updateCalibrationOverlay();
}

void MainWindow::updateCalibrationOverlay() {
    if (!calibrating_) return;
    CalibrationOverlay o;
    for (const PointPair& pp : calibrating_->pairs())
        o.points.emplace_back(pp.image.x(), pp.image.y());
    if (const auto& fit = calibrating_->fit()) {
        o.residualsPx = fit->residualsPx;
        o.candidate = fit->homography;
    }
    o.prompt = calibrating_->prompt();
    o.nextHint = calibrating_->nextHint();
    arena_->setCalibrationOverlay(o);
    QString info = o.prompt;
    if (!o.residualsPx.empty()) {
        QStringList r;
        for (std::size_t i = 0; i < o.residualsPx.size(); ++i)
            r << QStringLiteral("%1: %2").arg(i + 1).arg(o.residualsPx[i], 0, 'f', 2);
        info += QStringLiteral("\n") + tr("Residuals (px): %1").arg(r.join(QStringLiteral(", ")));
    }
    calibrationInfo_->setText(info);
    if (auto* accept =
            calibrationBar_->findChild<QPushButton*>(QStringLiteral("calibration-accept")))
        accept->setEnabled(calibrating_->fit().has_value());
}

void MainWindow::onCalibrationClick(QPointF image) {
    if (!calibrating_) return;
    if (!calibrating_->addClick(image))
        statusBar()->showMessage(tr("That point cannot be used"), 4000);
    updateCalibrationOverlay();
}

bool MainWindow::acceptCalibration() {
    if (!calibrating_ || !calibrating_->fit()) return false;
    calibration_ = *calibrating_->fit();
    calibratedShape_ = document_.maze().shape();
    calibratedCellSide_ = document_.maze().cellSide();
    cancelCalibration();
    applyCalibration();
    // Saved with the session (the folder is made now), and with every run that starts.
    QDir().mkpath(sessionDirectory_);
    const QString path = QDir(sessionDirectory_).filePath(QStringLiteral("calibration.json"));
    if (const std::string e = saveCalibrationFile(*calibration_, path); !e.empty())
        reportError(QStringLiteral("calibration-save"), QString::fromStdString(e));
    else
        statusBar()->showMessage(tr("Calibration accepted (RMS %1 px), saved as %2")
                                     .arg(calibration_->rmsPx, 0, 'f', 2)
                                     .arg(path),
                                 8000);
    prepareRig();
    return true;
}

void MainWindow::cancelCalibration() {
    calibrating_.reset();
    arena_->setCalibrationOverlay(std::nullopt);
    calibrationBar_->hide();
    if (!onRig()) arena_->setCameraFrame(QImage());
}

void MainWindow::saveCalibrationAs() {
    if (!calibration_) {
        reportError(QStringLiteral("calibration-save"),
                    tr("No calibration to save: calibrate or load one first"));
        return;
    }
    const QString path = QFileDialog::getSaveFileName(this, tr("Save calibration"), QString(),
                                                      tr("Calibration (*.json)"));
    if (path.isEmpty()) return;
    if (const std::string e = saveCalibrationFile(*calibration_, path); !e.empty())
        reportError(QStringLiteral("calibration-save"), QString::fromStdString(e));
    else
        statusBar()->showMessage(tr("Saved %1").arg(path), 5000);
}

MainWindow::~MainWindow() = default;

void MainWindow::buildActions() {
    QMenu* file = menuBar()->addMenu(tr("&File"));
    QAction* open = file->addAction(QIcon::fromTheme("document-open"), tr("&Open maze…"), this,
                                    &MainWindow::openMaze);
    open->setShortcut(QKeySequence::Open);
    QAction* save = file->addAction(QIcon::fromTheme("document-save"), tr("&Save maze"), this,
                                    [this] { saveMaze(false); });
    save->setShortcut(QKeySequence::Save);
    QAction* saveAs = file->addAction(tr("Save maze &as…"), this, [this] { saveMaze(true); });
    saveAs->setShortcut(QKeySequence::SaveAs);
    QAction* builtIn = file->addAction(tr("Open the paper's two-robot setup"), this, [this] {
        if (!confirmDiscard()) return;
        const MazeLoad load =
            loadMazeFile(QStringLiteral(":/coopdyna/mazes/paper-two-robots.maze"));
        if (load.maze) document_.reset(*load.maze, QString());
    });
    editActions_ << open << builtIn;
    file->addSeparator();
    file->addAction(tr("Open the session &folder"), this, [this] {
        if (!QFileInfo(sessionDirectory_).isDir()) {
            statusBar()->showMessage(
                tr("Nothing recorded yet: the session folder %1 is made when a run starts")
                    .arg(sessionDirectory_),
                6000);
            return;
        }
        QDesktopServices::openUrl(QUrl::fromLocalFile(sessionDirectory_));
    });
    QAction* resume = file->addAction(tr("&Resume session…"), this, [this] {
        if (!confirmDiscard()) return;
        const QString dir = QFileDialog::getExistingDirectory(
            this, tr("Resume a recorded session"), QFileInfo(sessionDirectory_).absolutePath());
        if (!dir.isEmpty()) resumeSession(dir);
    });
    resume->setToolTip(
        tr("Continue a recorded session from its last checkpoint (grid executor or rig)"));
    editActions_ << resume;
    file->addAction(tr("Export learning curves as &CSV…"), this, [this] { exportCurves(false); });
    file->addAction(tr("Export learning curves as &PNG…"), this, [this] { exportCurves(true); });
    file->addSeparator();
    QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
    quit->setShortcut(QKeySequence::Quit);

    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    QAction* undo = document_.undoStack()->createUndoAction(this, tr("&Undo"));
    undo->setShortcut(QKeySequence::Undo);
    undo->setIcon(QIcon::fromTheme("edit-undo"));
    QAction* redo = document_.undoStack()->createRedoAction(this, tr("&Redo"));
    redo->setShortcut(QKeySequence::Redo);
    redo->setIcon(QIcon::fromTheme("edit-redo"));
    edit->addAction(undo);
    edit->addAction(redo);
    edit->addSeparator();
    undoAction_ = undo;
    redoAction_ = redo;

    tools_ = new QActionGroup(this);
    const struct {
        MazeTool tool;
        QString text;
        QString tip;
    } tools[] = {
        {MazeTool::Obstacle, tr("Obstacles"),
         tr("Paint obstacle cells (drag); right button erases")},
        {MazeTool::Erase, tr("Erase"), tr("Erase obstacle cells (drag)")},
        {MazeTool::Goal, tr("Goal"), tr("Click the goal cell")},
        {MazeTool::Home, tr("Home"), tr("Click the home of the robot chosen beside")},
        {MazeTool::None, tr("Look"),
         tr("No editing: clicks do nothing (middle button or Ctrl+drag pans)")},
    };
    for (const auto& t : tools) {
        QAction* a = edit->addAction(t.text);
        a->setToolTip(t.tip);
        a->setCheckable(true);
        a->setData(static_cast<int>(t.tool));
        tools_->addAction(a);
        if (t.tool == MazeTool::Obstacle) a->setChecked(true);
        if (t.tool != MazeTool::None) editActions_ << a;
    }
    connect(tools_, &QActionGroup::triggered, this, [this](QAction* a) {
        arena_->setTool(static_cast<MazeTool>(a->data().toInt()));
        arena_->setEditingEnabled(arena_->editingEnabled());
    });

    QMenu* run = menuBar()->addMenu(tr("&Run"));
    QAction* start = run->addAction(tr("&Start / resume"), this, &MainWindow::startOrResume);
    start->setShortcut(Qt::Key_F5);
    run->addAction(tr("&Pause"), this, &MainWindow::pause)->setShortcut(Qt::Key_F6);
    QAction* step = run->addAction(tr("S&tep"), controls_, &TrialControlsPanel::stepClicked);
    step->setShortcut(Qt::Key_F7);
    run->addAction(tr("St&op"), this, &MainWindow::stop)->setShortcut(Qt::Key_F8);
    run->addSeparator();
    run->addAction(tr("&E-STOP (Esc)"), this, &MainWindow::emergencyStop);

    QMenu* camera = menuBar()->addMenu(tr("&Camera"));
    camera->addAction(tr("&Calibrate: click the maze corners"), this,
                      &MainWindow::beginCalibration);
    camera->addAction(tr("&Load calibration…"), this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, tr("Load calibration"), QString(),
                                                          tr("Calibration (*.json)"));
        if (!path.isEmpty()) loadCalibration(path);
    });
    camera->addAction(tr("&Save calibration as…"), this, &MainWindow::saveCalibrationAs);

    viewMenu_ = menuBar()->addMenu(tr("&View"));
    const struct {
        ArenaLayer layer;
        QString text;
    } layers[] = {
        {ArenaLayer::Grid, tr("Grid")},
        {ArenaLayer::Obstacles, tr("Obstacles")},
        {ArenaLayer::GoalAndHomes, tr("Goal and homes")},
        {ArenaLayer::Robots, tr("Robots")},
        {ArenaLayer::Targets, tr("Targets")},
        {ArenaLayer::PolicyArrows, tr("Policy arrows")},
        {ArenaLayer::EvaluationHeatMap, tr("Evaluation heat map")},
    };
    for (const auto& l : layers) {
        QAction* a = viewMenu_->addAction(l.text);
        a->setCheckable(true);
        a->setChecked(arena_->layers().testFlag(l.layer));
        a->setObjectName(QStringLiteral("layer-%1").arg(static_cast<unsigned>(l.layer)));
        const ArenaLayer layer = l.layer;
        connect(a, &QAction::toggled, this,
                [this, layer](bool on) { arena_->setLayerVisible(layer, on); });
    }
    viewMenu_->addSeparator();
    viewMenu_->addAction(tr("Reset zoom"), arena_, &ArenaView::resetZoom)
        ->setShortcut(QKeySequence(QStringLiteral("Ctrl+0")));
    viewMenu_->addSeparator();
}

void MainWindow::buildDocks() {
    setDockOptions(AnimatedDocks | AllowTabbedDocks | AllowNestedDocks);
    auto dock = [this](QWidget* w, const QString& title, const QString& name,
                       Qt::DockWidgetArea area) {
        auto* d = new QDockWidget(title, this);
        d->setObjectName(name);
        d->setWidget(w);
        addDockWidget(area, d);
        viewMenu_->addAction(d->toggleViewAction());
        return d;
    };
    dock(controls_, tr("Trial"), QStringLiteral("dock-trial"), Qt::LeftDockWidgetArea);
    QDockWidget* models =
        dock(models_, tr("World models"), QStringLiteral("dock-models"), Qt::RightDockWidgetArea);
    QDockWidget* curves = dock(curves_, tr("Learning curves"), QStringLiteral("dock-curves"),
                               Qt::BottomDockWidgetArea);
    auto* table = new QTableView;
    table->setModel(robotsModel_);
    table->verticalHeader()->hide();
    table->setSelectionBehavior(QAbstractItemView::SelectRows);
    table->horizontalHeader()->setStretchLastSection(true);
    table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    table->setAlternatingRowColors(true);
    QDockWidget* robots =
        dock(table, tr("Robots"), QStringLiteral("dock-robots"), Qt::BottomDockWidgetArea);
    splitDockWidget(curves, robots, Qt::Horizontal);
    resizeDocks({models}, {300}, Qt::Horizontal);
    resizeDocks({curves}, {250}, Qt::Vertical);
    resizeDocks({curves, robots}, {620, 520}, Qt::Horizontal);
}

void MainWindow::buildToolBars() {
    QToolBar* run = addToolBar(tr("Run"));
    run->setObjectName(QStringLiteral("toolbar-run"));
    auto* estop = new QAction(tr("E-STOP"), this);
    estop->setToolTip(tr("Emergency stop (Esc)"));
    connect(estop, &QAction::triggered, this, &MainWindow::emergencyStop);
    run->addAction(estop);
    if (QWidget* w = run->widgetForAction(estop))
        w->setStyleSheet(QStringLiteral(
            "background:#c62828;color:white;font-weight:bold;padding:3px 10px;border-radius:4px;"));

    QToolBar* edit = addToolBar(tr("Maze"));
    edit->setObjectName(QStringLiteral("toolbar-maze"));
    for (QAction* a : tools_->actions())
        edit->addAction(a);
    homeRobot_ = new QSpinBox;
    homeRobot_->setRange(1, kMaxMarkedHome);
    homeRobot_->setPrefix(tr("robot "));
    homeRobot_->setToolTip(tr("Whose home the Home tool sets"));
    connect(homeRobot_, &QSpinBox::valueChanged, arena_, &ArenaView::setHomeRobot);
    edit->addWidget(homeRobot_);
    edit->addSeparator();
    rows_ = new QSpinBox;
    rows_->setRange(1, kMaxMazeSide);
    rows_->setPrefix(tr("rows "));
    cols_ = new QSpinBox;
    cols_->setRange(1, kMaxMazeSide);
    cols_->setPrefix(tr("cols "));
    cellSide_ = new QDoubleSpinBox;
    cellSide_->setRange(0.01, 10);
    cellSide_->setDecimals(3);
    cellSide_->setSingleStep(0.05);
    cellSide_->setSuffix(tr(" m/cell"));
    for (QAbstractSpinBox* box :
         {static_cast<QAbstractSpinBox*>(rows_), static_cast<QAbstractSpinBox*>(cols_),
          static_cast<QAbstractSpinBox*>(cellSide_)}) {
        box->setKeyboardTracking(false);
        edit->addWidget(box);
    }
    connect(rows_, &QSpinBox::valueChanged, this,
            [this](int r) { document_.resize(r, document_.maze().cols()); });
    connect(cols_, &QSpinBox::valueChanged, this,
            [this](int c) { document_.resize(document_.maze().rows(), c); });
    connect(cellSide_, &QDoubleSpinBox::valueChanged, &document_, &MazeDocument::setCellSide);
    editWidgets_ << homeRobot_ << rows_ << cols_ << cellSide_;

    QToolBar* view = addToolBar(tr("View"));
    view->setObjectName(QStringLiteral("toolbar-view"));
    view->addWidget(new QLabel(tr(" Arrows of ")));
    focus_ = new QComboBox;
    focus_->setToolTip(tr("Whose policy arrows (and heat map) the arena shows"));
    view->addWidget(focus_);
    view->addWidget(new QLabel(tr(" heat map ")));
    heatLeg_ = new QComboBox;
    heatLeg_->addItem(tr("forward V"));
    heatLeg_->addItem(tr("back V"));
    view->addWidget(heatLeg_);
    connect(focus_, &QComboBox::currentIndexChanged, this, &MainWindow::applyFocus);
    connect(heatLeg_, &QComboBox::currentIndexChanged, this,
            [this](int i) { arena_->setHeatMapLeg(i == 0 ? Leg::Forward : Leg::Back); });
}

void MainWindow::buildStatusBar() {
    stateLabel_ = statusField(tr("ready"), tr("Engine state"));
    tickLabel_ = statusField(QString(), tr("Run and tick"));
    rateLabel_ = statusField(tr("0 ticks/s"), tr("Real decisions of the team per second"));
    planningLabel_ =
        statusField(tr("0 planning steps/s"), tr("Hypothetical Dyna steps per second, all robots"));
    cameraLabel_ = statusField(tr("camera: n/a"), tr("Camera frame rate (rig only)"));
    trackingLabel_ = statusField(tr("tracking: n/a"), tr("Tracking time per frame (rig only)"));
    controlLabel_ = statusField(tr("control: n/a"), tr("Radio control rate per robot (rig only)"));
    rigLabel_ = statusField(tr("grid executor"), tr("What runs the trials"));
    cellLabel_ = statusField(QString(), tr("Cell under the mouse"));
    statusBar()->addWidget(cellLabel_);
    for (QLabel* l : {stateLabel_, tickLabel_, rateLabel_, planningLabel_, cameraLabel_,
                      trackingLabel_, controlLabel_, rigLabel_})
        statusBar()->addPermanentWidget(l);
}

void MainWindow::updateFocusChoices(int robots) {
    const int keep = focus_->currentIndex();
    const QSignalBlocker block(focus_);
    focus_->clear();
    for (int r = 1; r <= robots; ++r)
        focus_->addItem(tr("robot %1 (%2)").arg(r).arg(robotColourName(r)), r);
    if (robots > 1) focus_->addItem(tr("all robots"), 0);
    focus_->addItem(tr("nobody"), -1);
    focus_->setCurrentIndex(keep >= 0 && keep < robots ? keep : 0);
    applyFocus();
}

void MainWindow::applyFocus() {
    const int who = focus_->currentData().toInt();
    std::vector<int> robots;
    if (who > 0) robots.push_back(who);
    const int n = arena_->team() ? static_cast<int>(arena_->team()->robots.size())
                                 : controls_->config().robots;
    if (who == 0)
        for (int r = 1; r <= n; ++r)
            robots.push_back(r);
    arena_->setFocusRobots(std::move(robots));
}

void MainWindow::onMazeChanged() {
    const Maze& m = document_.maze();
    arena_->setMaze(m);
    controls_->setMazeShape(m.rows(), m.cols());
    if (state_ != EngineState::Running && state_ != EngineState::Paused) {
        // An edited maze makes the last run's picture stale: show where the robots will start.
        if (arena_->team() &&
            !(arena_->team()->maze == m &&
              static_cast<int>(arena_->team()->robots.size()) == controls_->config().robots)) {
            arena_->setTeam(nullptr);
            robotsModel_->setTeam(nullptr);
        }
        arena_->setPlannedHomes(robotHomes(m, controls_->config().robots));
    }
    for (QSpinBox* box : {rows_, cols_}) {
        const QSignalBlocker block(box);
        box->setValue(box == rows_ ? m.rows() : m.cols());
    }
    const QSignalBlocker block(cellSide_);
    cellSide_->setValue(m.cellSide());
    const QString problem = checkTrialSetup(m, controls_->config());
    if (problem.isEmpty()) banner_->clearCause(QStringLiteral("setup"));
    // The simulated camera frames the maze it is given: a new shape or cell side moves the picture,
    // so an operator's calibration of the old one no longer holds there (a real camera stays put).
    if (rig_ && !rig_->hardware()) {
        if (calibration_ &&
            (m.shape() != calibratedShape_ || m.cellSide() != calibratedCellSide_)) {
            calibration_.reset();
            statusBar()->showMessage(
                tr("The simulated camera reframed the new maze: back to its own calibration"),
                6000);
        }
        if (!calibration_) arena_->setHomography(overlayHomography());
    }
    prepareRig();
    updateTitle();
}

void MainWindow::updateTitle() {
    const QString name =
        document_.path().isEmpty()
            ? (document_.maze().name().empty() ? tr("untitled")
                                               : QString::fromStdString(document_.maze().name()))
            : QFileInfo(document_.path()).fileName();
    setWindowTitle(
        tr("%1%2 — coopdyna").arg(name, document_.modified() ? QStringLiteral(" *") : QString()));
}

void MainWindow::startOrResume() {
    // state_ may lag the worker by a queued signal; the worker itself ignores a start while running
    // and resumes a paused run whatever setup comes with the request (a setup is for new runs).
    if (state_ != EngineState::Paused && state_ != EngineState::Running) {
        const TrialSetup setup{document_.maze(), controls_->config(), sessionDirectory_};
        if (const QString problem = checkTrialSetup(setup.maze, setup.config); !problem.isEmpty()) {
            reportError(QStringLiteral("setup"), tr("Cannot start: %1").arg(problem));
            return;
        }
        // Curves average runs of one experiment: a different maze or setting starts them afresh.
        const QString key = runSignature(setup);
        if (key != lastRunSignature_) curves_->clear();
        lastRunSignature_ = key;
        if (onRig()) {
            if (calibrating_) cancelCalibration();
            rig_->prepare(RigSetup{setup,
                                   calibration_
                                       ? std::optional<PlaneHomography>(calibration_->homography)
                                       : std::nullopt,
                                   calibration_ ? calibrationToJson(*calibration_) : QByteArray()});
        } else {
            engine_.setSetup(setup);
        }
    }
    if (onRig())
        rig_->start();
    else
        engine_.start();
}

QString MainWindow::runSignature(const TrialSetup& setup) const {
    QJsonObject signature = experimentConfigJson(setup.config);
    signature.remove("seed");
    return QString::fromUtf8(QJsonDocument(signature).toJson(QJsonDocument::Compact)) +
           QString::fromStdString(formatMaze(setup.maze));
}

void MainWindow::resumeSession(const QString& directory) {
    if (rig_->state() == EngineState::Running || rig_->state() == EngineState::Paused ||
        engine_.state() == EngineState::Running || engine_.state() == EngineState::Paused) {
        reportError(QStringLiteral("resume"),
                    tr("Cannot resume %1: a run is going; stop it first").arg(directory));
        return;
    }
    if (calibrating_) cancelCalibration();
    // The worker checks the folder and answers with sessionResumed (then the window takes the
    // session's maze and settings) or with an error naming the file. The checkpoint's options line
    // says which runner recorded it; an unreadable one goes to the grid worker, which names the
    // problem.
    if (sessionCheckpointKind(directory) == SessionKind::Rig)
        rig_->resumeSession(directory);
    else
        engine_.resumeSession(directory);
}

void MainWindow::emergencyStop() {
    // Both: the rig's radio and supervisor at once, and the grid executor.
    rig_->emergencyStop();
    engine_.emergencyStop();
    statusBar()->showMessage(tr("E-STOP: all robots stopped"), 10000);
}

void MainWindow::reportError(const QString& cause, const QString& message) {
    qCWarning(lcGui).noquote() << cause << message;
    if (!banner_->report(cause, message)) statusBar()->showMessage(message, 6000);
}

void MainWindow::onStateChanged(EngineState state) {
    state_ = state;
    const bool active = state == EngineState::Running || state == EngineState::Paused;
    document_.setLocked(active);
    arena_->setEditingEnabled(!active);
    for (QAction* a : editActions_)
        a->setEnabled(!active);
    // Undo and redo are edits too. While locked the stack cannot change, so its own enabling of
    // these actions cannot undo this.
    undoAction_->setEnabled(!active && document_.undoStack()->canUndo());
    redoAction_->setEnabled(!active && document_.undoStack()->canRedo());
    for (QWidget* w : editWidgets_)
        w->setEnabled(!active);
    controls_->setEngineState(state);
    stateLabel_->setText(QString::fromLatin1(engineStateName(state)));
    stateLabel_->setStyleSheet(
        state == EngineState::EmergencyStopped
            ? QStringLiteral("color:white;background:#c62828;font-weight:bold;")
        : state == EngineState::Running ? QStringLiteral("color:#1b5e20;font-weight:bold;")
                                        : QString());
    if (!active) onMazeChanged();
}

void MainWindow::onSnapshot(TeamSnapshotPtr snapshot) {
    if (!snapshot) return;
    tickLabel_->setText(tr("run %1 · tick %2").arg(snapshot->run).arg(snapshot->tick));
    rateLabel_->setText(tr("%1ticks/s").arg(statusRateText(snapshot->ticksPerSecond)));
    planningLabel_->setText(
        tr("%1planning steps/s").arg(statusRateText(snapshot->planningStepsPerSecond)));
    if (snapshot->rig) {
        rateLabel_->setText(tr("%1decisions/s").arg(statusRateText(snapshot->ticksPerSecond)));
        cameraLabel_->setText(tr("camera %1 fps").arg(snapshot->cameraFps, 0, 'f', 1));
        trackingLabel_->setText(
            tr("tracking %1 ms/frame").arg(snapshot->trackingMsPerFrame, 0, 'f', 1));
        controlLabel_->setText(tr("control %1 Hz").arg(snapshot->controlRate, 0, 'f', 1));
    } else {
        cameraLabel_->setText(tr("camera: n/a"));
        trackingLabel_->setText(tr("tracking: n/a"));
        controlLabel_->setText(tr("control: n/a"));
    }
    const bool n = !arena_->team() || arena_->team()->robots.size() != snapshot->robots.size();
    arena_->setTeam(snapshot);
    if (n) applyFocus();
    models_->setTeam(snapshot);
    robotsModel_->setTeam(snapshot);
}

void MainWindow::openMaze() {
    if (!confirmDiscard()) return;
    QSettings settings;
    const QString start = settings.value(QStringLiteral("maze/last")).toString();
    const QString path = QFileDialog::getOpenFileName(this, tr("Open maze"), start,
                                                      tr("Mazes (*.maze);;All files (*)"));
    if (path.isEmpty()) return;
    const MazeLoad load = loadMazeFile(path);
    if (!load.maze) {
        reportError(QStringLiteral("maze-file"), QString::fromStdString(load.error));
        return;
    }
    banner_->clearCause(QStringLiteral("maze-file"));
    document_.reset(*load.maze, path);
    settings.setValue(QStringLiteral("maze/last"), path);
}

bool MainWindow::saveMaze(bool askPath) {
    QString path = document_.path();
    if (askPath || path.isEmpty() || path.startsWith(':')) {
        QSettings settings;
        path = QFileDialog::getSaveFileName(this, tr("Save maze"),
                                            settings.value(QStringLiteral("maze/last")).toString(),
                                            tr("Mazes (*.maze)"));
        if (path.isEmpty()) return false;
        if (!path.endsWith(QLatin1String(".maze"))) path += QStringLiteral(".maze");
    }
    if (const std::string e = saveMazeFile(document_.maze(), path); !e.empty()) {
        reportError(QStringLiteral("maze-save"), QString::fromStdString(e));
        return false;
    }
    banner_->clearCause(QStringLiteral("maze-save"));
    document_.setPath(path);
    document_.markSaved();
    QSettings().setValue(QStringLiteral("maze/last"), path);
    statusBar()->showMessage(tr("Saved %1").arg(path), 5000);
    return true;
}

bool MainWindow::confirmDiscard() {
    if (!document_.modified()) return true;
    const auto answer = QMessageBox::question(
        this, tr("Unsaved maze"), tr("The maze has unsaved edits. Save them?"),
        QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
    if (answer == QMessageBox::Cancel) return false;
    if (answer == QMessageBox::Save) return saveMaze(false);
    return true;
}

void MainWindow::exportCurves(bool png) {
    const QString path = QFileDialog::getSaveFileName(
        this, png ? tr("Export curves as PNG") : tr("Export curves as CSV"), QString(),
        png ? tr("PNG images (*.png)") : tr("CSV (*.csv)"));
    if (path.isEmpty()) return;
    const QString e = png ? curves_->exportPng(path) : curves_->exportCsv(path);
    if (!e.isEmpty())
        reportError(QStringLiteral("export"), e);
    else
        statusBar()->showMessage(tr("Exported %1").arg(path), 5000);
}

void MainWindow::restoreSettings() {
    QSettings s;
    if (!restoreGeometry(s.value(QStringLiteral("window/geometry")).toByteArray()))
        resize(1440, 900);
    restoreState(s.value(QStringLiteral("window/state")).toByteArray());
    if (s.contains(QStringLiteral("trial/speed")))
        controls_->setTicksPerSecond(s.value(QStringLiteral("trial/speed")).toDouble());
    if (s.contains(QStringLiteral("trial/config")))
        controls_->setConfig(configFromJson(
            QJsonDocument::fromJson(s.value(QStringLiteral("trial/config")).toByteArray())
                .object()));
}

void MainWindow::saveSettings() {
    QSettings s;
    s.setValue(QStringLiteral("window/geometry"), saveGeometry());
    s.setValue(QStringLiteral("window/state"), saveState());
    s.setValue(QStringLiteral("trial/speed"), controls_->ticksPerSecond());
    s.setValue(
        QStringLiteral("trial/config"),
        QJsonDocument(experimentConfigJson(controls_->config())).toJson(QJsonDocument::Compact));
    if (!document_.path().isEmpty() && !document_.path().startsWith(':'))
        s.setValue(QStringLiteral("maze/last"), document_.path());
}

void MainWindow::closeEvent(QCloseEvent* event) {
    if (options_.screenshot.isEmpty() && !confirmDiscard()) {
        event->ignore();
        return;
    }
    engine_.stop();
    rig_->stop();
    if (options_.screenshot.isEmpty()) saveSettings();
    event->accept();
}

} // namespace coopdyna
