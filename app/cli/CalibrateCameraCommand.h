// `coopdyna-cli calibrate-camera`: lens intrinsics (camera matrix, distortion) from chessboard
// photos.
#pragma once

#include <QStringList>

namespace coopdyna::cli {

int runCalibrateCameraCommand(const QStringList& args);

} // namespace coopdyna::cli
