// What the station's rig runs on and with: the rig's settings (simulated or hardware) and a run's
// setup (maze, parameters, calibration).
#pragma once

#include "TrialSetup.h"
#include "rig/RigConfigFile.h"
#include "vision/CameraGroundMap.h"
#include "vision/RobotMarkerConfig.h"

#include <QByteArray>
#include <QMetaType>
#include <QString>
#include <optional>

namespace coopdyna {

struct RigBackendSettings {
    bool hardware = false;
    QString camera; // hardware: device number, /dev/video*, file or URL
    QString serial; // hardware: the radio's serial port
    int baud = 1200;
    rig::RobotsConfig robots; // physics (sim) and controller
    RobotMarkerConfig markers = defaultRobotMarkerConfig();
    double timeScale = 1.0;   // sim: rig seconds per wall second
    double trackingRate = 15; // sim: camera frames (and control cycles) per rig second
};

// What the rig runs: the trial's maze and parameters plus the calibration in use (image -> ground).
struct RigSetup {
    TrialSetup trial;
    // raw pixels -> floor (with the lens undistortion when the calibration has intrinsics)
    std::optional<CameraGroundMap> calibration; // sim: nullopt = the simulated camera's own
    QByteArray calibrationJson;                 // written to the session folder when a run starts
};

} // namespace coopdyna

Q_DECLARE_METATYPE(coopdyna::RigSetup)
