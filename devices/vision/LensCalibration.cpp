#include "vision/LensCalibration.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

namespace coopdyna {

std::vector<cv::Point3f> chessboardObjectPoints(const ChessboardSpec& board) {
    std::vector<cv::Point3f> out;
    out.reserve(static_cast<std::size_t>(board.cols * board.rows));
    for (int r = 0; r < board.rows; ++r)
        for (int c = 0; c < board.cols; ++c)
            out.emplace_back(static_cast<float>(c * board.squareM),
                             static_cast<float>(r * board.squareM), 0.0f);
    return out;
}

std::optional<std::vector<cv::Point2f>> findChessboard(const cv::Mat& image,
                                                       const ChessboardSpec& board) {
    if (image.empty()) return std::nullopt;
    cv::Mat grey;
    if (image.channels() == 3)
        cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    else if (image.channels() == 4)
        cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
    else
        grey = image;
    std::vector<cv::Point2f> corners;
    if (!cv::findChessboardCorners(grey, cv::Size(board.cols, board.rows), corners,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
        return std::nullopt;
    // cornerSubPix takes a half window. OpenCV's calibration sample uses 11 (a 23 x 23 window),
    // which on small squares reaches the neighbouring corners and pulls the estimate; here the
    // window stays inside one square (half of the smallest corner spacing), at most 11 x 11.
    float spacing = 1e9f;
    for (std::size_t i = 1; i < corners.size(); ++i)
        if (i % static_cast<std::size_t>(board.cols) != 0)
            spacing = std::min(spacing, static_cast<float>(cv::norm(corners[i] - corners[i - 1])));
    const int half = std::clamp(static_cast<int>(spacing / 2) - 1, 2, 5);
    cv::cornerSubPix(grey, corners, cv::Size(half, half), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01));
    return corners;
}

LensCalibration calibrateLens(const std::vector<std::vector<cv::Point2f>>& views,
                              const ChessboardSpec& board, cv::Size imageSize) {
    if (static_cast<int>(views.size()) < kMinLensViews)
        throw LensCalibrationError("need at least " + std::to_string(kMinLensViews) +
                                   " views with the whole board, got " +
                                   std::to_string(views.size()));
    if (imageSize.width < 1 || imageSize.height < 1)
        throw LensCalibrationError("the image size is unknown");
    const std::vector<cv::Point3f> object = chessboardObjectPoints(board);
    for (std::size_t i = 0; i < views.size(); ++i)
        if (views[i].size() != object.size())
            throw LensCalibrationError("view " + std::to_string(i + 1) + " has " +
                                       std::to_string(views[i].size()) + " corners, the board " +
                                       std::to_string(object.size()));
    const std::vector<std::vector<cv::Point3f>> objects(views.size(), object);
    cv::Mat k, d;
    std::vector<cv::Mat> rvecs, tvecs;
    double rms = 0;
    try {
        rms = cv::calibrateCamera(objects, views, imageSize, k, d, rvecs, tvecs);
    } catch (const cv::Exception& e) {
        throw LensCalibrationError(std::string("calibrateCamera failed: ") + e.what());
    }
    if (!std::isfinite(rms) || k.empty() || d.total() < 5)
        throw LensCalibrationError("calibrateCamera failed (degenerate views?)");
    LensCalibration out;
    CameraIntrinsics& c = out.intrinsics;
    for (int r = 0; r < 3; ++r)
        for (int col = 0; col < 3; ++col)
            c.cameraMatrix(r, col) = k.at<double>(r, col);
    for (int i = 0; i < 5; ++i)
        c.distCoeffs[static_cast<std::size_t>(i)] = d.at<double>(i);
    c.imageWidth = imageSize.width;
    c.imageHeight = imageSize.height;
    c.rmsPx = rms;
    c.views = static_cast<int>(views.size());
    for (std::size_t i = 0; i < views.size(); ++i) {
        std::vector<cv::Point2f> projected;
        cv::projectPoints(object, rvecs[i], tvecs[i], k, d, projected);
        double sum = 0;
        for (std::size_t j = 0; j < projected.size(); ++j) {
            const cv::Point2f e = projected[j] - views[i][j];
            sum += e.dot(e);
        }
        out.viewRmsPx.push_back(std::sqrt(sum / static_cast<double>(projected.size())));
        out.rvecs.emplace_back(rvecs[i]);
        out.tvecs.emplace_back(tvecs[i]);
    }
    return out;
}

} // namespace coopdyna
