#include "cli/CalibrateCameraCommand.h"

#include "cli/CliSupport.h"
#include "vision/LensCalibration.h"

#include <QFileInfo>
#include <QRegularExpression>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>

namespace coopdyna::cli {

namespace {

// `--images A B C ...`: every argument after --images up to the next option is an image.
QStringList takeImages(QStringList& args) {
    QStringList images;
    for (qsizetype i = 1; i < args.size();) {
        if (args[i] != QLatin1String("--images")) {
            ++i;
            continue;
        }
        args.removeAt(i);
        while (i < args.size() && !args[i].startsWith(QLatin1String("--")))
            images << args.takeAt(i);
    }
    return images;
}

} // namespace

int runCalibrateCameraCommand(const QStringList& argsIn) {
    QStringList args = argsIn;
    const QStringList images = takeImages(args);
    QCommandLineParser p;
    p.setApplicationDescription(
        "Fits the lens intrinsics (camera matrix, distortion k1 k2 p1 p2 k3) to photos of a\n"
        "chessboard held in front of the camera at different angles (OpenCV's calibrateCamera).\n"
        "Usage: calibrate-camera --images FILE... --board COLSxROWS --square METRES [--out FILE]");
    p.addHelpOption();
    p.addOptions({
        {"board", "Inner corners of the chessboard, COLSxROWS (e.g. 9x6).", "COLSxROWS"},
        {"square", "Side of one square in metres.", "METRES"},
        {"out", "Write the intrinsics as JSON to FILE.", "FILE"},
    });
    parseOrThrow(p, args);
    if (p.isSet("help")) {
        printHelp(p, "calibrate-camera");
        std::puts("  --images FILE...             The chessboard photos (at least 3 with the "
                  "whole board).");
        return kExitOk;
    }
    if (images.isEmpty()) throw BadInput("--images FILE... is required");
    if (!p.isSet("board")) throw BadInput("--board COLSxROWS is required");
    if (!p.isSet("square")) throw BadInput("--square METRES is required");
    static const QRegularExpression boardRe(QStringLiteral("^([0-9]{1,3})x([0-9]{1,3})$"));
    const auto m = boardRe.match(p.value("board"));
    ChessboardSpec board;
    if (!m.hasMatch())
        throw BadInput("--board: '" + p.value("board").toStdString() +
                       "' is not COLSxROWS (inner corners, e.g. 9x6)");
    board.cols = m.captured(1).toInt();
    board.rows = m.captured(2).toInt();
    if (board.cols < 3 || board.rows < 3 || board.cols > 100 || board.rows > 100)
        throw BadInput("--board: each side must have 3..100 inner corners");
    board.squareM = doubleOption(p, "square");
    if (!(board.squareM > 0 && board.squareM <= 10))
        throw BadInput("--square must be in (0, 10] metres");

    std::vector<std::vector<cv::Point2f>> views;
    cv::Size size;
    QString sizeFrom;
    for (const QString& path : images) {
        if (!QFileInfo(path).isFile()) throw BadInput(path.toStdString() + ": no such file");
        const cv::Mat image = cv::imread(path.toStdString(), cv::IMREAD_GRAYSCALE);
        if (image.empty()) throw BadInput(path.toStdString() + ": not an image OpenCV can read");
        if (size.width == 0) {
            size = image.size();
            sizeFrom = path;
        } else if (image.size() != size) {
            throw BadInput(path.toStdString() + ": " + std::to_string(image.cols) + "x" +
                           std::to_string(image.rows) + ", but " + sizeFrom.toStdString() + " is " +
                           std::to_string(size.width) + "x" + std::to_string(size.height) +
                           ": all views must come from one camera");
        }
        const auto corners = findChessboard(image, board);
        if (!corners) {
            std::printf("skipped: %s (no %dx%d board found)\n", qPrintable(path), board.cols,
                        board.rows);
            continue;
        }
        std::printf("found: %s\n", qPrintable(path));
        views.push_back(*corners);
    }
    std::printf("views: %zu of %lld used\n", views.size(), static_cast<long long>(images.size()));
    LensCalibration fit;
    try {
        fit = calibrateLens(views, board, size);
    } catch (const LensCalibrationError& e) {
        throw BadInput(e.what());
    }
    const CameraIntrinsics& c = fit.intrinsics;
    std::printf("image_size: %dx%d\n", c.imageWidth, c.imageHeight);
    std::puts("camera_matrix:");
    for (int r = 0; r < 3; ++r)
        std::printf("  % .10g % .10g % .10g\n", c.cameraMatrix(r, 0), c.cameraMatrix(r, 1),
                    c.cameraMatrix(r, 2));
    std::printf("dist_coeffs (k1 k2 p1 p2 k3): % .8g % .8g % .8g % .8g % .8g\n", c.distCoeffs[0],
                c.distCoeffs[1], c.distCoeffs[2], c.distCoeffs[3], c.distCoeffs[4]);
    std::puts("view_rms_px:");
    for (std::size_t i = 0; i < fit.viewRmsPx.size(); ++i)
        std::printf("  %zu: %.4f\n", i + 1, fit.viewRmsPx[i]);
    if (p.isSet("out")) {
        const std::string error = saveIntrinsicsFile(c, p.value("out"));
        if (!error.empty()) throw std::runtime_error(error);
        std::printf("written: %s\n", qPrintable(p.value("out")));
    }
    std::printf("rms_px: %.6f\n", c.rmsPx);
    return kExitOk;
}

} // namespace coopdyna::cli
