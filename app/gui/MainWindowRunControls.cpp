// The main window's run controls: Start / Resume, Pause, Stop, E-STOP and its release, and the
// resume of a recorded session: each goes to the session (app/run/RunSession.h), which sends it to
// the backend that runs.
#include "LearningCurvesView.h"
#include "MainWindow.h"
#include "TrialControlsPanel.h"
#include "vision/CalibrationFile.h"

#include <QStatusBar>

namespace coopdyna {

void MainWindow::pause() {
    if (session_->state() != EngineState::Running) {
        refuse(WindowCause::RefusedPause, tr("Nothing to pause: no trial is running"));
        return;
    }
    session_->pause();
}

void MainWindow::stop() {
    if (!session_->current().runGoing() && !latched_) {
        refuse(WindowCause::RefusedStop, tr("Nothing to stop: no trial is running"));
        return;
    }
    if (!confirmRunLoss(RunLoss::Stop)) return;
    stopCause_ = RunCause::OperatorStop;
    session_->stop();
}

void MainWindow::releaseEmergencyStop() {
    if (!latched_) {
        refuse(WindowCause::RefusedStart, tr("Nothing to release: no E-STOP holds a run"));
        return;
    }
    if (!ask(tr("Release the E-STOP"),
             tr("The robots will drive again: run %1 goes on from where it stood. Is the arena "
                "clear?")
                 .arg(runNumber_),
             tr("Release and go on")))
        return;
    session_->releaseEmergencyStop();
    statusBar()->showMessage(tr("E-STOP released: run %1 goes on").arg(runNumber_), 8000);
}

void MainWindow::acceptTrackedCells() {
    if (!session_->traits().acceptsTrackedCells) return;
    session_->acceptTrackedCells();
}

void MainWindow::startOrResume() {
    if (latched_) {
        refuse(WindowCause::RefusedStart,
               tr("The E-STOP holds run %1: release it (Release E-STOP…) to go on, or Stop it (F8) "
                  "to end it")
                   .arg(runNumber_));
        return;
    }
    // state_ may lag the worker by a queued signal; the worker itself ignores a start while running
    // and resumes a paused run whatever setup comes with the request (a setup is for new runs).
    if (state_ != EngineState::Paused && state_ != EngineState::Running) {
        if (!confirmRunLoss(RunLoss::NewStart)) return;
        recordingFailed_ = false; // the new run's own recording
        TrialSetup setup{document_.maze(), controls_->config(), sessionDirectory_};
        // `--planning auto` is the rig's: the grid executor keeps K fixed.
        const BackendTraits traits = session_->traits();
        if (options_.planningAuto && traits.planningAuto)
            setup.config.planning = PlanningMode::Auto;
        if (const QString problem = checkTrialSetup(setup.maze, setup.config); !problem.isEmpty()) {
            reportCause(RunCause::Setup, tr("Cannot start: %1").arg(problem));
            return;
        }
        // Curves average runs of one experiment: a different maze or setting starts them afresh.
        const QString key = runSignature(setup);
        if (key != lastRunSignature_) curves_->clear();
        curves_->setReferenceMaze(setup.maze, setup.config.robots);
        lastRunSignature_ = key;
        if (setup.config.robots > traits.maxRobots) {
            reportError(WindowCause::RigMarkers, rigMarkersProblem(setup.config.robots));
            return;
        }
        if (traits.camera && calibrating_) cancelCalibration();
        session_->prepare(RigSetup{
            setup,
            calibration_ ? std::optional<CameraGroundMap>(calibration_->groundMap()) : std::nullopt,
            calibration_ ? calibrationToJson(*calibration_) : QByteArray()});
    }
    session_->start();
}

void MainWindow::resumeSession(const QString& directory) {
    if (session_->anyRunGoing() || latched_) {
        reportCause(RunCause::Resume,
                    tr("Cannot resume %1: a run is going; stop it first").arg(directory));
        return;
    }
    if (calibrating_) cancelCalibration();
    // The backend checks the folder and answers with sessionResumed (then the window takes the
    // session's maze and settings) or with an error naming the file. The checkpoint's options line
    // says which kind of run recorded it (RunSession::resumeSession).
    session_->resumeSession(directory);
}

void MainWindow::emergencyStop() {
    // Every backend: the rig's radio and supervisor at once, and the grid executor.
    session_->emergencyStop();
    statusBar()->showMessage(tr("E-STOP: all robots stopped; the run is held until you release "
                                "it (Release E-STOP…) or stop it (F8)"),
                             10000);
}

} // namespace coopdyna
