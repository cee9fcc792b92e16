// The maze in the main window (following its homes and focus choices when it changes, its title,
// its files: open, save) and what the window asks before something is lost: an unsaved maze, a
// run (Stop, a new Start, quitting); the curves' export.
#include "ArenaView.h"
#include "EmergencyStopKey.h"
#include "LearningCurvesView.h"
#include "MainWindow.h"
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

namespace coopdyna {

void MainWindow::followMazeHomes() {
    // A maze with only `S` does not say how many robots (the others start next to S): keep the
    // number; one that marks homes 2..N is a setup for N robots.
    int homes = 0;
    for (int r = 1; r <= kMaxMarkedHome; ++r)
        if (document_.maze().markedHome(r)) homes = r;
    ExperimentConfig c = controls_->config();
    if (homes < 2 || c.robots == homes) return;
    const int was = c.robots;
    c.robots = homes;
    c.mode = ExperimentMode::Cooperative; // a team is always cooperative
    controls_->setConfig(c);
    updateFocusChoices(homes);
    onMazeChanged();
    statusBar()->showMessage(
        tr("The maze marks homes for %1 robots: Robots is now %1 (was %2)").arg(homes).arg(was),
        8000);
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
    // A run going, paused or held by a latched E-STOP takes the edit as a change of its world
    // (sent to it: sendMazeChange); its picture stays.
    if (!document_.runGoing()) {
        // An edited maze makes the last run's picture stale: show where the robots will start. The
        // picture is kept, not thrown away (issue 27: one stray click wiped every arrow, and Undo
        // brought the maze back but not the arrows): Undo back to the run's maze shows it again.
        const auto fits = [&](const TeamSnapshotPtr& team) {
            return team && team->maze == m &&
                   static_cast<int>(team->robots.size()) == controls_->config().robots;
        };
        if (arena_->team() && !fits(arena_->team())) {
            learned_ = arena_->team();
            arena_->setTeam(nullptr);
            robotsModel_->setTeam(nullptr);
            banner_->report(
                WindowCause::LearnedKept,
                tr("The maze (or the number of robots) no longer matches run %1: its learned "
                   "policies are kept, not shown; Undo back to its maze shows them again (the "
                   "session folder keeps them too). The next Start learns afresh on this maze.")
                    .arg(learned_->run));
        } else if (!arena_->team() && fits(learned_)) {
            arena_->setTeam(learned_);
            robotsModel_->setTeam(learned_);
            learned_.reset();
            banner_->clearCause(WindowCause::LearnedKept);
            statusBar()->showMessage(tr("Back on the run's maze: its learned policies are shown"),
                                     6000);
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
    if (problem.isEmpty()) clearCause(RunCause::Setup);
    // The simulated camera frames the maze it is given: a new shape or cell side moves the picture,
    // so an operator's calibration of the old one no longer holds there (a real camera stays put).
    if (session_ && simulatedCamera()) {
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

void MainWindow::openMaze() {
    if (!confirmDiscard()) return;
    QSettings settings;
    const QString start = settings.value(QStringLiteral("maze/last")).toString();
    const QString path = QFileDialog::getOpenFileName(this, tr("Open maze"), start,
                                                      tr("Mazes (*.maze);;All files (*)"));
    if (path.isEmpty()) return;
    if (openMazeFile(path)) settings.setValue(QStringLiteral("maze/last"), path);
}

bool MainWindow::openMazeFile(const QString& path) {
    if (state_ == EngineState::Running || state_ == EngineState::Paused) {
        refuse(WindowCause::RefusedOpen,
               tr("Cannot open a maze while a run is going: stop it first"));
        return false;
    }
    const MazeLoad load = loadMazeFile(path);
    if (!load.maze) {
        // One line for the maze file: a second bad file replaces the first one's error.
        reportError(WindowCause::MazeFile, QString::fromStdString(load.error));
        return false;
    }
    banner_->clearCause(WindowCause::MazeFile);
    document_.reset(*load.maze, path);
    followMazeHomes();
    return true;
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
        reportError(WindowCause::MazeSave, QString::fromStdString(e));
        return false;
    }
    banner_->clearCause(WindowCause::MazeSave);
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
        reportError(WindowCause::Export, e);
    else
        statusBar()->showMessage(tr("Exported %1").arg(path), 5000);
}

bool MainWindow::ask(const QString& title, const QString& text, const QString& yes) {
    if (confirm_) return confirm_(title, text);
    if (!options_.screenshot.isEmpty()) return true; // a screenshot run has no operator to ask
    QMessageBox box(QMessageBox::Question, title, text, QMessageBox::Cancel, this);
    box.setObjectName(QStringLiteral("confirm-run-loss"));
    QPushButton* go = box.addButton(yes, QMessageBox::AcceptRole);
    box.setDefaultButton(go);
    box.setEscapeButton(QMessageBox::Cancel);
    box.exec();
    return box.clickedButton() == go;
}

// Quit and Stop while a run goes, and a new Start after a run that was stopped before its end (or
// whose recording failed), ask first (issue 27: Ctrl+Q quit at once, Stop and Start discarded a run
// without asking, while maze edits did ask). E-STOP never asks.
bool MainWindow::confirmRunLoss(RunLoss what) {
    const EngineState s = session_->state();
    // A run held by a latched E-STOP is going too: Quit and Stop would end it.
    const bool going = s == EngineState::Running || s == EngineState::Paused || latched_;
    const bool interrupted = s == EngineState::Stopped || s == EngineState::EmergencyStopped;
    const QString where =
        status_->progressText().isEmpty() ? QString() : tr(" at %1").arg(status_->progressText());
    const QString resume =
        recordingFailed_
            ? tr("Its recording failed, so the session folder may not hold all of it.")
            : tr("Its checkpoint stays in the session folder %1: File ▸ Resume session… "
                 "continues it.")
                  .arg(sessionDirectory_);
    switch (what) {
    case RunLoss::Quit:
        if (!going && !(recordingFailed_ && runNumber_ > 0)) return true;
        return ask(
            tr("Quit during a run?"),
            going
                ? tr("Run %1 is going%2. Quitting stops it. %3").arg(runNumber_).arg(where, resume)
                : tr("Run %1's recording failed: quitting loses what was not written.")
                      .arg(runNumber_),
            tr("Quit"));
    case RunLoss::Stop:
        if (!going) return true;
        return ask(tr("Stop the run?"),
                   tr("Stop run %1%2? Start then begins a new run, it does not continue this one. "
                      "%3 (To stop the robots at once, use E-STOP: it never asks.)")
                       .arg(runNumber_)
                       .arg(where, resume),
                   tr("Stop"));
    case RunLoss::NewStart:
        if (!interrupted && !(recordingFailed_ && s == EngineState::Finished)) return true;
        return ask(
            tr("Start a new run?"),
            interrupted
                ? tr("Run %1 ended before its last trial%2. Start begins a new run "
                     "from scratch; it does not continue run %1. %3")
                      .arg(runNumber_)
                      .arg(where, resume)
                : tr("Run %1's recording failed: a new run leaves it incomplete.").arg(runNumber_),
            tr("Start a new run"));
    }
    return true;
}

void MainWindow::closeEvent(QCloseEvent* event) {
    if (!confirmRunLoss(RunLoss::Quit) || (options_.screenshot.isEmpty() && !confirmDiscard())) {
        event->ignore();
        return;
    }
    session_->stopAll();
    if (options_.screenshot.isEmpty()) saveSettings();
    event->accept();
}

void MainWindow::setMazeChangeTiming(MazeChangeTiming timing) {
    changeTiming_ = timing;
    if (changeTimingGroup_)
        for (QAction* a : changeTimingGroup_->actions())
            a->setChecked(a->data().toInt() == int(timing));
    onStateChanged(state_); // the tools' tooltips say when an edit takes effect
}

QString MainWindow::runChangeRefusal(const Maze& after) const {
    const TeamSnapshotPtr& team = arena_->team();
    if (!team) return {}; // the runner checks it where the team stands
    std::vector<RobotCell> robots;
    for (const RobotSnapshot& r : team->robots) {
        if (r.finished && !team->rig) continue; // on the grid a finished robot leaves the arena
        robots.push_back(RobotCell{r.id, r.position, false, r.home, !r.finished});
        if (r.drivingTo && *r.drivingTo != r.position)
            robots.push_back(RobotCell{r.id, *r.drivingTo, true, r.home, !r.finished});
    }
    const QString why = checkRunChange(document_.maze(), after, robots);
    return why.isEmpty() ? QString() : tr("Cannot change the maze now: %1").arg(why);
}

void MainWindow::sendMazeChange() {
    const MazeChangeRequest request{document_.maze(), changeTiming_};
    session_->changeMaze(request);
    statusBar()->showMessage(changeTiming_ == MazeChangeTiming::NextDecision
                                 ? tr("Maze edit sent: it takes effect at the next decision")
                                 : tr("Maze edit sent: it takes effect when the team begins its "
                                      "next trial"),
                             6000);
}

void MainWindow::onMazeChangeRefused(const QString& why, const Maze& running) {
    refuse(WindowCause::RefusedEdit, tr("The run did not take the maze edit: %1").arg(why));
    if (document_.runGoing()) document_.takeBack(running);
}

void MainWindow::onMazeChangeApplied(const QString& at, const QString& text) {
    const QString message = tr("Maze changed after %1: %2").arg(at, text);
    statusBar()->showMessage(message, 8000);
    logMessage(message);
}

} // namespace coopdyna
