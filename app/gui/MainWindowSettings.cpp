// The main window's saved settings (QSettings) and the adjustment of old ones that no longer fit
// the rig.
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
#include <limits>

namespace coopdyna {

QString MainWindow::rigMarkersProblem(int robots) const {
    return tr("The rig's markers describe %1 robots, not %2: choose at most %1 robots on the rig, "
              "give --robots-config with markers for %2, or run on the fast (grid) executor")
        .arg(rigRobotLimit())
        .arg(robots);
}

int MainWindow::rigRobotLimit() const {
    const RunBackend* camera = session_->camera();
    return camera ? camera->traits().maxRobots : std::numeric_limits<int>::max();
}

// An earlier session may have left settings the rig cannot run (an 8-robot grid run, and the rig's
// markers describe 2): the rig gets what it can run, and the operator is told what changed.
void MainWindow::adjustRestoredSettings() {
    ExperimentConfig c = controls_->config();
    const int limit = session_->traits().maxRobots;
    if (c.robots <= limit) return;
    const int saved = c.robots;
    c.robots = limit;
    if (c.robots > 1 && c.mode != ExperimentMode::Cooperative) c.mode = ExperimentMode::Cooperative;
    controls_->setConfig(c);
    reportError(WindowCause::Settings,
                tr("The saved settings had %1 robots; the rig's markers describe %2, so robots is "
                   "now %2 (the grid executor runs any number; --robots-config gives markers for "
                   "more)")
                    .arg(saved)
                    .arg(limit));
}

void MainWindow::restoreSettings() {
    QSettings s;
    if (!restoreGeometry(s.value(QStringLiteral("window/geometry")).toByteArray()))
        resize(1440, 900);
    restoreState(s.value(QStringLiteral("window/state")).toByteArray());
    if (s.contains(QStringLiteral("trial/speed")))
        controls_->setTicksPerSecond(s.value(QStringLiteral("trial/speed")).toDouble());
    // The simulated rig's time scale is the operator's, like the grid's speed: a session resumed
    // after a restart runs at the scale last chosen (--time-scale overrides it).
    if (s.contains(QStringLiteral("rig/time-scale")))
        controls_->setRigTimeScale(s.value(QStringLiteral("rig/time-scale")).toDouble());
    if (s.contains(QStringLiteral("trial/config")))
        controls_->setConfig(experimentConfigFromJsonOrDefaults(
            QJsonDocument::fromJson(s.value(QStringLiteral("trial/config")).toByteArray())
                .object()));
}

void MainWindow::saveSettings() {
    QSettings s;
    s.setValue(QStringLiteral("window/geometry"), saveGeometry());
    s.setValue(QStringLiteral("window/state"), saveState());
    s.setValue(QStringLiteral("trial/speed"), controls_->ticksPerSecond());
    s.setValue(QStringLiteral("rig/time-scale"), controls_->rigTimeScale());
    s.setValue(
        QStringLiteral("trial/config"),
        QJsonDocument(experimentConfigJson(controls_->config())).toJson(QJsonDocument::Compact));
    if (!document_.path().isEmpty() && !document_.path().startsWith(':'))
        s.setValue(QStringLiteral("maze/last"), document_.path());
}

} // namespace coopdyna
