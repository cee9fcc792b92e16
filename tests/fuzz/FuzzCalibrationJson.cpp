// libFuzzer target: a calibration JSON either loads (and then saves to JSON that loads to the same
// homography, points, image size and lens) or is refused with an error that starts with the source
// name
// (`fuzz:LINE:COL:` for a JSON syntax error).
#include "FuzzRefusal.h"
#include "vision/CalibrationFile.h"

#include <cstdlib>

using namespace coopdyna;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const QByteArray json(reinterpret_cast<const char*>(data), static_cast<qsizetype>(size));
    const CalibrationLoad load = calibrationFromJson(json, "fuzz");
    if (!load.calibration) {
        if (!fuzz::namesTheSource(load.error, "fuzz", json)) std::abort();
        return 0;
    }
    if (!load.error.empty()) std::abort();
    const Calibration& c = *load.calibration;
    const CalibrationLoad back = calibrationFromJson(calibrationToJson(c), "again");
    if (!back.calibration) std::abort();
    const Calibration& b = *back.calibration;
    if (!c.homography.groundToImage().allFinite()) std::abort(); // an accepted H is invertible
    if (b.homography.imageToGround() != c.homography.imageToGround()) std::abort();
    if (b.imageWidth != c.imageWidth || b.imageHeight != c.imageHeight) std::abort();
    if (b.pairs.size() != c.pairs.size()) std::abort();
    for (std::size_t i = 0; i < b.pairs.size(); ++i)
        if (b.pairs[i].image != c.pairs[i].image || b.pairs[i].ground != c.pairs[i].ground)
            std::abort();
    // The lens (optional "camera") survives the round trip too.
    if (b.camera.has_value() != c.camera.has_value()) std::abort();
    if (c.camera && (b.camera->cameraMatrix != c.camera->cameraMatrix ||
                     b.camera->distCoeffs != c.camera->distCoeffs ||
                     b.camera->imageWidth != c.camera->imageWidth))
        std::abort();
    return 0;
}
