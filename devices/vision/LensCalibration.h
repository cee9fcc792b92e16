// Chessboard lens calibration: finds a board's inner corners in a view and fits the camera matrix
// and distortion (OpenCV's findChessboardCorners, cornerSubPix, calibrateCamera).
#pragma once

#include "vision/CameraIntrinsics.h"

#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <vector>

namespace coopdyna {

// A chessboard of `cols` x `rows` inner corners and squares of `squareM` metres.
struct ChessboardSpec {
    int cols = 9;
    int rows = 6;
    double squareM = 0.025;
};

class LensCalibrationError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

inline constexpr int kMinLensViews = 3;

// The board's inner corners in `image` (grey or BGR), refined to sub-pixel accuracy, in OpenCV's
// row-major order; nullopt where the whole board is not seen.
std::optional<std::vector<cv::Point2f>> findChessboard(const cv::Mat& image,
                                                       const ChessboardSpec& board);

struct LensCalibration {
    CameraIntrinsics intrinsics;   // rmsPx: OpenCV's RMS reprojection error over all corners
    std::vector<double> viewRmsPx; // per view, in the order given
    std::vector<cv::Vec3d> rvecs;  // the board's pose in each view
    std::vector<cv::Vec3d> tvecs;
};

// Fits the intrinsics (cv::calibrateCamera, OpenCV's default model k1 k2 p1 p2 k3) to the corners
// of each view. Throws LensCalibrationError with fewer than kMinLensViews views, a view with the
// wrong number of corners, or a failed fit.
LensCalibration calibrateLens(const std::vector<std::vector<cv::Point2f>>& views,
                              const ChessboardSpec& board, cv::Size imageSize);

// The board's corners on its own plane (z = 0), in findChessboard's order.
std::vector<cv::Point3f> chessboardObjectPoints(const ChessboardSpec& board);

} // namespace coopdyna
