#include "cli/CalibrateCommand.h"

#include "cli/CliSupport.h"
#include "files/TextFileReader.h"
#include "vision/CalibrationFile.h"
#include "vision/CalibrationPointsFormat.h"
#include "vision/CameraIntrinsics.h"

#include <QRegularExpression>
#include <cstdio>
#include <optional>

namespace coopdyna::cli {

int runCalibrateCommand(const QStringList& args) {
    QCommandLineParser p;
    p.setApplicationDescription(
        "Fits the image -> ground homography (paper, eq. 2) from point pairs.\n"
        "FILE has one `u v x y` per line (pixels, metres); `#` starts a comment.");
    p.addHelpOption();
    p.addOptions({
        {"points", "The correspondences, one `u v x y` per line.", "FILE"},
        {"out", "Write the calibration as JSON to FILE.", "FILE"},
        {"ransac", "Fit with RANSAC (more than 4 points), rejecting mis-clicks."},
        {"ransac-threshold", "RANSAC inlier threshold in pixels (default 3).", "PX", "3"},
        {"image-size", "The camera image size, stored in the JSON (default unknown: 0x0).", "WxH"},
        {"camera",
         "Lens intrinsics (calibrate-camera --out): the clicked points are undistorted first, and "
         "the calibration keeps the lens so that tracking undistorts the markers too.",
         "CAMERA.json"},
    });
    parseOrThrow(p, args);
    if (p.isSet("help")) {
        printHelp(p, "calibrate");
        return kExitOk;
    }
    if (!p.isSet("points")) throw BadInput("--points FILE is required");
    CalibrationOptions options;
    if (p.isSet("ransac")) options.method = FitMethod::Ransac;
    options.ransacThresholdPx = doubleOption(p, "ransac-threshold");
    if (!(options.ransacThresholdPx > 0)) throw BadInput("--ransac-threshold must be positive");
    int width = 0, height = 0;
    if (p.isSet("image-size")) {
        static const QRegularExpression size(QStringLiteral("^([0-9]{1,5})x([0-9]{1,5})$"));
        const auto m = size.match(p.value("image-size"));
        if (!m.hasMatch())
            throw BadInput("--image-size: '" + p.value("image-size").toStdString() +
                           "' is not WIDTHxHEIGHT");
        width = m.captured(1).toInt();
        height = m.captured(2).toInt();
    }

    std::optional<CameraIntrinsics> camera;
    if (p.isSet("camera")) {
        const IntrinsicsLoad load = loadIntrinsicsFile(p.value("camera"));
        if (!load.intrinsics) throw BadInput(load.error);
        camera = load.intrinsics;
        if (width == 0) {
            width = camera->imageWidth;
            height = camera->imageHeight;
        } else if (width != camera->imageWidth || height != camera->imageHeight) {
            throw BadInput("--image-size " + std::to_string(width) + "x" + std::to_string(height) +
                           " differs from " + p.value("camera").toStdString() + "'s image_size " +
                           std::to_string(camera->imageWidth) + "x" +
                           std::to_string(camera->imageHeight));
        }
    }

    const QString path = p.value("points");
    const TextFile file = readTextFile(path);
    if (!file.error.empty()) throw BadInput(file.error);
    Calibration calibration;
    try {
        const auto pairs = parseCalibrationPoints(file.text, path.toStdString());
        calibration = fitCalibration(pairs, options, width, height, camera);
    } catch (const PointsFormatError& e) {
        throw BadInput(e.what());
    } catch (const CalibrationError& e) {
        throw BadInput(path.toStdString() + ": " + e.what());
    }

    const Eigen::Matrix3d& h = calibration.homography.imageToGround();
    std::puts("H (image -> ground):");
    for (int r = 0; r < 3; ++r)
        std::printf("  % .12g % .12g % .12g\n", h(r, 0), h(r, 1), h(r, 2));
    if (camera)
        std::printf("lens: %s (fx %.2f, k1 %.4f): points undistorted before the fit\n",
                    qPrintable(p.value("camera")), camera->fx(), camera->distCoeffs[0]);
    std::puts(camera ? "residuals_px (undistorted pixels):" : "residuals_px:");
    for (std::size_t i = 0; i < calibration.pairs.size(); ++i)
        std::printf("  %zu: %.4f%s\n", i + 1, calibration.residualsPx[i],
                    calibration.inliers[i] ? "" : " (outlier)");
    if (p.isSet("out")) {
        const std::string error = saveCalibrationFile(calibration, p.value("out"));
        if (!error.empty()) throw std::runtime_error(error);
        std::printf("written: %s\n", qPrintable(p.value("out")));
    }
    std::printf("rms_px: %.6f\n", calibration.rmsPx);
    return kExitOk;
}

} // namespace coopdyna::cli
