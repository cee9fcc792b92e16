// Saves and loads a ground-plane calibration as JSON: image size, point pairs, `H` (image ->
// ground), `rms_px`.
#pragma once

#include "vision/HomographyCalibration.h"

#include <QByteArray>
#include <QString>
#include <optional>
#include <string>

namespace coopdyna {

// {"image_size": [w, h], "points": [{"u":..,"v":..,"x":..,"y":..}, ...],
//  "H": [[h00,h01,h02],[h10,h11,h12],[h20,h21,h22]], "residuals_px": [...], "rms_px": r}
// `image_size` is [0, 0] when unknown. `H` maps homogeneous image pixels to ground metres.
// Optional "camera": the lens intrinsics (CameraIntrinsics.h); then `H` maps undistorted pixels,
// the points hold the raw clicked pixels and the residuals are in undistorted pixels.
QByteArray calibrationToJson(const Calibration& calibration);

struct CalibrationLoad {
    std::optional<Calibration> calibration;
    std::string error; // `SOURCE: what is wrong`, empty on success
};

// Parses `json`; `source` names it in errors. `H` is taken as stored (it must be finite and
// invertible); the residuals are recomputed from the points.
CalibrationLoad calibrationFromJson(const QByteArray& json, const std::string& source);

CalibrationLoad loadCalibrationFile(const QString& path);

// Writes atomically; returns an empty string on success, else the error naming the file.
std::string saveCalibrationFile(const Calibration& calibration, const QString& path);

} // namespace coopdyna
