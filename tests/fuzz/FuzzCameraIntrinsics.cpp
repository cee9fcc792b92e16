// libFuzzer target: a lens intrinsics JSON (calibrate-camera --out) either loads (then it writes
// back to JSON that loads to the same model, and undistorting the image's corners and centre
// neither crashes nor leaves non-finite pixels for a sane lens) or is refused with an error that
// starts with the source name (`fuzz:LINE:COL:` for a JSON syntax error).
#include "FuzzRefusal.h"
#include "vision/CameraIntrinsics.h"

#include <cmath>
#include <cstdlib>

using namespace coopdyna;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const QByteArray json(reinterpret_cast<const char*>(data), static_cast<qsizetype>(size));
    const IntrinsicsLoad load = intrinsicsFromJson(json, "fuzz");
    if (!load.intrinsics) {
        if (!fuzz::namesTheSource(load.error, "fuzz", json)) std::abort();
        return 0;
    }
    const CameraIntrinsics& c = *load.intrinsics;
    if (!(c.fx() >= 1 && c.fy() >= 1 && c.imageWidth >= 1 && c.imageHeight >= 1)) std::abort();
    const IntrinsicsLoad back = intrinsicsFromJson(intrinsicsToJson(c), "again");
    if (!back.intrinsics) std::abort();
    const CameraIntrinsics& b = *back.intrinsics;
    if (b.cameraMatrix != c.cameraMatrix || b.distCoeffs != c.distCoeffs ||
        b.imageWidth != c.imageWidth || b.imageHeight != c.imageHeight || b.views != c.views ||
        b.rmsPx != c.rmsPx)
        std::abort();
    // Any accepted model can be applied (OpenCV must not throw); a mild lens gives finite pixels.
    const std::vector<Eigen::Vector2d> probes{{0, 0},
                                              {c.imageWidth - 1.0, c.imageHeight - 1.0},
                                              {c.imageWidth / 2.0, c.imageHeight / 2.0}};
    const auto flat = c.undistort(probes);
    if (flat.size() != probes.size()) std::abort();
    bool mild = c.cameraMatrix(0, 1) == 0;
    for (const double k : c.distCoeffs)
        mild = mild && std::abs(k) < 1e-3;
    if (mild)
        for (const auto& p : flat)
            if (!p.allFinite()) std::abort();
    return 0;
}
