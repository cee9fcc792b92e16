// The main window's click-to-calibrate workflow and the calibration in use (docs/gui.md,
// "Click-to-calibrate"): begin, clicks, accept, cancel, load and save.
#include "ArenaView.h"
#include "EmergencyStopKey.h"
#include "LearningCurvesView.h"
#include "LensCalibrationDialog.h"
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

// What a calibration's numbers say: four points fit exactly (no error estimate), more give an RMS.
static QString calibrationQuality(const Calibration& c) {
    if (c.pairs.size() == 4)
        return QObject::tr("exact fit of 4 points, no error estimate (add points to get one)");
    return QObject::tr("RMS %1 px over %2 points").arg(c.rmsPx, 0, 'f', 2).arg(c.pairs.size());
}

bool MainWindow::simulatedCamera() const {
    const RunBackend* camera = session_->camera();
    return camera && camera->traits().simulatedCamera;
}

PlaneHomography MainWindow::overlayHomography() const {
    if (calibration_) return calibration_->homography;
    return stationCameraHomography(document_.maze());
}

void MainWindow::applyCalibration() {
    if (calibration_ || simulatedCamera())
        arena_->setGroundMap(calibration_ ? calibration_->groundMap()
                                          : CameraGroundMap(overlayHomography()));
    else
        arena_->clearHomography();
    if (calibration_) session_->setCalibration(calibration_->groundMap());
    status_->setCameraTip(
        calibration_ ? tr("Camera frames shown per wall second; calibration: %1")
                           .arg(calibrationQuality(*calibration_))
                     : tr("Camera frames shown per wall second; calibration: the simulated "
                          "camera's own"));
}

void MainWindow::loadCalibration(const QString& path) {
    const CalibrationLoad load = loadCalibrationFile(path);
    if (!load.calibration) {
        reportError(WindowCause::CalibrationFile, QString::fromStdString(load.error));
        return;
    }
    banner_->clearCause(WindowCause::CalibrationFile);
    calibration_ = *load.calibration;
    calibratedShape_ = document_.maze().shape();
    calibratedCellSide_ = document_.maze().cellSide();
    applyCalibration();
}

void MainWindow::beginCalibration() {
    if (lastFrame_.isNull()) {
        refuse(WindowCause::RefusedCalibrate, tr("Cannot calibrate: no camera image yet"));
        return;
    }
    if (const RunBackend* camera = session_->camera(); camera && camera->runGoing()) {
        refuse(WindowCause::RefusedCalibrate,
               tr("Cannot calibrate while a trial runs on the rig: stop it (F8) first"));
        return;
    }
    banner_->clearCause(WindowCause::RefusedCalibrate);
    std::optional<PlaneHomography> previous;
    if (calibration_ || simulatedCamera()) previous = overlayHomography();
    calibrating_ = std::make_unique<CalibrationSession>(document_.maze(), lastFrame_.width(),
                                                        lastFrame_.height(), previous);
    // Clicks are undistorted with the lens saved from Camera > Calibrate lens, else the loaded one.
    const auto* lensDialog = findChild<LensCalibrationDialog*>();
    calibrating_->setLens(lensDialog && lensDialog->savedIntrinsics()
                              ? lensDialog->savedIntrinsics()
                          : calibration_ ? calibration_->camera
                                         : std::nullopt);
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
        // Four points fit exactly: their residuals are zero by construction, not a measurement.
        if (!calibrating_->exactFit()) o.residualsPx = fit->residualsPx;
        o.candidate = fit->homography;
    }
    o.prompt = calibrating_->prompt();
    o.nextHint = calibrating_->nextHint();
    arena_->setCalibrationOverlay(o);
    QStringList lines{o.prompt, calibrating_->fitSummary()};
    if (!o.residualsPx.empty()) {
        QStringList r;
        for (std::size_t i = 0; i < o.residualsPx.size(); ++i)
            r << QStringLiteral("%1: %2").arg(i + 1).arg(o.residualsPx[i], 0, 'f', 2);
        lines << tr("Residuals (px): %1").arg(r.join(QStringLiteral(", ")));
    } else {
        lines << QString();
    }
    calibrationInfo_->setText(lines.join(QLatin1Char('\n')));
    calibrationInfo_->setToolTip(lines.join(QLatin1Char('\n')).trimmed());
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
        reportError(WindowCause::CalibrationSave, QString::fromStdString(e));
    else
        statusBar()->showMessage(tr("Calibration accepted (%1), saved as %2")
                                     .arg(calibrationQuality(*calibration_), path),
                                 8000);
    prepareRig();
    return true;
}

void MainWindow::cancelCalibration() {
    calibrating_.reset();
    arena_->setCalibrationOverlay(std::nullopt);
    calibrationBar_->hide();
    if (!session_->traits().camera) arena_->setCameraFrame(QImage());
}

void MainWindow::saveCalibrationAs() {
    if (!calibration_) {
        reportError(WindowCause::CalibrationSave,
                    tr("No calibration to save: calibrate or load one first"));
        return;
    }
    const QString path = QFileDialog::getSaveFileName(this, tr("Save calibration"), QString(),
                                                      tr("Calibration (*.json)"));
    if (path.isEmpty()) return;
    if (const std::string e = saveCalibrationFile(*calibration_, path); !e.empty())
        reportError(WindowCause::CalibrationSave, QString::fromStdString(e));
    else
        statusBar()->showMessage(tr("Saved %1").arg(path), 5000);
}

} // namespace coopdyna
