// The main window's menus, docks, toolbars and status bar.
#include "ArenaView.h"
#include "EmergencyStopKey.h"
#include "LearningCurvesView.h"
#include "LensCalibrationDialog.h"
#include "MainWindow.h"
#include "NoticeBanner.h"
#include "ReplayWindow.h"
#include "RobotColours.h"
#include "RobotsTableModel.h"
#include "RobotsTableView.h"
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

namespace coopdyna {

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
        followMazeHomes();
    });
    editActions_ << open << builtIn;
    file->addSeparator();
    file->addAction(tr("Open the session &folder"), this, &MainWindow::openSessionFolder);
    QAction* resume = file->addAction(tr("&Resume session…"), this, [this] {
        if (!confirmDiscard()) return;
        const QString dir = QFileDialog::getExistingDirectory(
            this, tr("Resume a recorded session"), QFileInfo(sessionDirectory_).absolutePath());
        if (!dir.isEmpty()) resumeSession(dir);
    });
    resume->setToolTip(
        tr("Continue a recorded session from its last checkpoint (grid executor or rig)"));
    editActions_ << resume;
    // Playback in a window of its own (docs/recording.md): nothing in it changes a run.
    file->addAction(tr("Open &recording…"), this, [this] {
        const QString dir = QFileDialog::getExistingDirectory(
            this, tr("Open a recorded session"), QFileInfo(sessionDirectory_).absolutePath());
        if (dir.isEmpty()) return;
        QString error;
        std::unique_ptr<ReplayWindow> replay = ReplayWindow::open(dir, error);
        if (!replay) return QMessageBox::warning(this, tr("Open recording"), error), void();
        replay->setAttribute(Qt::WA_DeleteOnClose);
        replay.release()->show();
    });
    file->addAction(tr("Export learning curves as &CSV…"), this, [this] { exportCurves(false); });
    file->addAction(tr("Export learning curves as &PNG…"), this, [this] { exportCurves(true); });
    file->addSeparator();
    QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
    quit->setShortcut(QKeySequence::Quit);

    QMenu* edit = menuBar()->addMenu(tr("&Edit"));
    // Undo and redo go through the document, which asks a run going whether it can take them.
    QUndoStack* stack = document_.undoStack();
    QAction* undo = new QAction(tr("&Undo"), this);
    undo->setObjectName(QStringLiteral("edit-undo"));
    undo->setEnabled(stack->canUndo());
    connect(undo, &QAction::triggered, &document_, &MazeDocument::undo);
    connect(stack, &QUndoStack::canUndoChanged, undo, &QAction::setEnabled);
    connect(stack, &QUndoStack::undoTextChanged, undo, [undo](const QString& text) {
        undo->setText(text.isEmpty() ? tr("&Undo") : tr("&Undo %1").arg(text));
    });
    undo->setShortcut(QKeySequence::Undo);
    undo->setIcon(QIcon::fromTheme("edit-undo"));
    QAction* redo = new QAction(tr("&Redo"), this);
    redo->setObjectName(QStringLiteral("edit-redo"));
    redo->setEnabled(stack->canRedo());
    connect(redo, &QAction::triggered, &document_, &MazeDocument::redo);
    connect(stack, &QUndoStack::canRedoChanged, redo, &QAction::setEnabled);
    connect(stack, &QUndoStack::redoTextChanged, redo, [redo](const QString& text) {
        redo->setText(text.isEmpty() ? tr("&Redo") : tr("&Redo %1").arg(text));
    });
    // Ctrl+Y too, whatever the platform's own binding (Ctrl+Shift+Z here).
    QList<QKeySequence> redoKeys = QKeySequence::keyBindings(QKeySequence::Redo);
    if (!redoKeys.contains(QKeySequence(QStringLiteral("Ctrl+Y"))))
        redoKeys << QKeySequence(QStringLiteral("Ctrl+Y"));
    redo->setShortcuts(redoKeys);
    redo->setIcon(QIcon::fromTheme("edit-redo"));
    edit->addAction(undo);
    edit->addAction(redo);
    edit->addSeparator();
    undoAction_ = undo;
    redoAction_ = redo;
    // When an edit during a run takes effect (issue 29).
    QMenu* timing = edit->addMenu(tr("Maze edits in a &run take effect"));
    changeTimingGroup_ = new QActionGroup(this);
    for (const auto& [t, text] :
         {std::pair{MazeChangeTiming::NextDecision, tr("At the next &decision")},
          std::pair{MazeChangeTiming::BetweenTrials, tr("&Between trials (when the team begins "
                                                        "its next trial)")}}) {
        QAction* a = timing->addAction(text);
        a->setCheckable(true);
        a->setChecked(t == changeTiming_);
        a->setData(int(t));
        a->setObjectName(QStringLiteral("maze-change-") + mazeChangeTimingKey(t));
        changeTimingGroup_->addAction(a);
        connect(a, &QAction::triggered, this, [this, t = t] { setMazeChangeTiming(t); });
    }
    edit->addSeparator();

    tools_ = new QActionGroup(this);
    const struct {
        MazeTool tool;
        QString text;
        QString tip;
    } tools[] = {
        {MazeTool::None, tr("Look"),
         tr("No editing: clicks do nothing (middle button or Ctrl+drag pans). The default, so "
            "that a stray click cannot change the maze")},
        {MazeTool::Obstacle, tr("Obstacles"),
         tr("Paint obstacle cells (drag); right button erases")},
        {MazeTool::Erase, tr("Erase"), tr("Erase obstacle cells (drag)")},
        {MazeTool::Goal, tr("Goal"), tr("Click the goal cell")},
        {MazeTool::Home, tr("Home"), tr("Click the home of the robot chosen beside")},
    };
    for (const auto& t : tools) {
        QAction* a = edit->addAction(t.text);
        a->setToolTip(t.tip);
        a->setStatusTip(t.tip);
        a->setCheckable(true);
        a->setData(static_cast<int>(t.tool));
        tools_->addAction(a);
        a->setObjectName(QStringLiteral("tool-%1").arg(t.text.toLower()));
        if (t.tool == MazeTool::None) a->setChecked(true);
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
    // The label shows the keys; the keys themselves are the application-wide filter
    // (EmergencyStopKey): F12 always, Esc when no menu, dialog or editor takes it.
    run->addAction(tr("&E-STOP\tF12, Esc"), this, &MainWindow::emergencyStop)
        ->setObjectName(QStringLiteral("action-estop"));
    releaseAction_ =
        run->addAction(tr("&Release E-STOP…"), this, &MainWindow::releaseEmergencyStop);
    releaseAction_->setObjectName(QStringLiteral("action-release-estop"));
    releaseAction_->setEnabled(false);

    QMenu* camera = menuBar()->addMenu(tr("&Camera"));
    camera->addAction(tr("&Calibrate: click the maze corners"), this,
                      &MainWindow::beginCalibration);
    camera->addAction(tr("&Load calibration…"), this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, tr("Load calibration"), QString(),
                                                          tr("Calibration (*.json)"));
        if (!path.isEmpty()) loadCalibration(path);
    });
    camera->addAction(tr("&Save calibration as…"), this, &MainWindow::saveCalibrationAs);
    camera->addAction(tr("Calibrate &lens…"), this, [this] {
        // One dialog per window: the lens it saves is the one click-to-calibrate uses.
        auto* dialog = findChild<LensCalibrationDialog*>();
        if (!dialog)
            dialog =
                new LensCalibrationDialog([this] { return lastFrame_; },
                                          QDir(sessionDirectory_).filePath("camera.json"), this);
        dialog->show();
    });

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
    buildHelpMenu();
}

void MainWindow::buildDocks() {
    setDockOptions(AnimatedDocks | AllowTabbedDocks | AllowNestedDocks);
    // The trial settings (with their E-STOP button) take the whole left side; the curves and the
    // robots table sit under the arena and the world models.
    setCorner(Qt::BottomLeftCorner, Qt::LeftDockWidgetArea);
    auto dock = [this](QWidget* w, const QString& title, const QString& name,
                       Qt::DockWidgetArea area) {
        auto* d = new QDockWidget(title, this);
        d->setObjectName(name);
        d->setWidget(w);
        addDockWidget(area, d);
        viewMenu_->addAction(d->toggleViewAction());
        return d;
    };
    // The settings scroll when the window is short, so that their height does not squeeze the
    // learning curves below the size at which their labels fit.
    auto* trialScroll = new QScrollArea;
    trialScroll->setWidget(controls_);
    trialScroll->setWidgetResizable(true);
    trialScroll->setFrameShape(QFrame::NoFrame);
    trialScroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    trialScroll->setMinimumWidth(controls_->sizeHint().width() + 16);
    dock(trialScroll, tr("Trial"), QStringLiteral("dock-trial"), Qt::LeftDockWidgetArea);
    QDockWidget* models =
        dock(models_, tr("World models"), QStringLiteral("dock-models"), Qt::RightDockWidgetArea);
    QDockWidget* curves = dock(curves_, tr("Learning curves"), QStringLiteral("dock-curves"),
                               Qt::BottomDockWidgetArea);
    auto* table = new RobotsTableView(robotsModel_); // its columns: widgets/RobotsTableView.h
    QDockWidget* robots =
        dock(table, tr("Robots"), QStringLiteral("dock-robots"), Qt::BottomDockWidgetArea);
    splitDockWidget(curves, robots, Qt::Horizontal);
    // Every message of the session in full, and the session folder (tabbed with the robots).
    QDockWidget* messages = dock(buildMessagesPane(), tr("Messages"),
                                 QStringLiteral("dock-messages"), Qt::BottomDockWidgetArea);
    tabifyDockWidget(robots, messages);
    robots->raise();
    resizeDocks({models}, {300}, Qt::Horizontal);
    resizeDocks({curves}, {curves_->minimumHeight()}, Qt::Vertical);
    resizeDocks({curves, robots}, {620, 520}, Qt::Horizontal);
}

void MainWindow::buildToolBars() {
    QToolBar* run = addToolBar(tr("Run"));
    run->setObjectName(QStringLiteral("toolbar-run"));
    auto* estop = new QAction(tr("E-STOP"), this);
    estop->setToolTip(EmergencyStopKey::keysTip());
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
    focus_->setObjectName(QStringLiteral("arrows-of"));
    focus_->setToolTip(tr("Whose policy arrows (and heat map) the arena shows"));
    view->addWidget(focus_);
    // The one heat-map selector (issue 27: the toolbar said "forward V", the world models
    // "Evaluation, forward leg (to the goal)"): which evaluation the world models show, and the
    // arena too while View > Evaluation heat map is on.
    view->addWidget(new QLabel(tr(" heat map ")));
    heatLeg_ = new QComboBox;
    heatLeg_->setObjectName(QStringLiteral("heat-map"));
    heatLeg_->setToolTip(tr("The evaluation function V drawn as a heat map: in the world models, "
                            "and on the arena while View ▸ Evaluation heat map is on"));
    heatLeg_->addItem(tr("none"));
    heatLeg_->addItem(tr("forward leg V (to the goal)"));
    heatLeg_->addItem(tr("back leg V (home)"));
    heatLeg_->setCurrentIndex(1);
    view->addWidget(heatLeg_);
    connect(focus_, &QComboBox::currentIndexChanged, this, &MainWindow::applyFocus);
    QAction* arenaHeat = findChild<QAction*>(
        QStringLiteral("layer-%1").arg(static_cast<unsigned>(ArenaLayer::EvaluationHeatMap)));
    connect(heatLeg_, &QComboBox::currentIndexChanged, this, [this, arenaHeat](int i) {
        const std::optional<Leg> leg = i == 1   ? std::optional(Leg::Forward)
                                       : i == 2 ? std::optional(Leg::Back)
                                                : std::nullopt;
        models_->setHeatMap(leg);
        if (leg) arena_->setHeatMapLeg(*leg);
        if (!leg && arenaHeat) arenaHeat->setChecked(false);
    });
    // Turning the arena's heat map on with "none" chosen picks the forward leg.
    if (arenaHeat)
        connect(arenaHeat, &QAction::toggled, this, [this](bool on) {
            if (on && heatLeg_->currentIndex() == 0) heatLeg_->setCurrentIndex(1);
        });
}

void MainWindow::buildStatusBar() {
    status_ = new StatusFields(statusBar());
}

} // namespace coopdyna
