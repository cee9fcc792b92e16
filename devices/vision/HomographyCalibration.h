// Fits the image -> ground homography of eq. (2) from clicked correspondences, refusing degenerate
// input.
#pragma once

#include "geometry/PlaneHomography.h"
#include "grid/Maze.h"
#include "vision/CameraGroundMap.h"
#include "vision/CameraIntrinsics.h"

#include <Eigen/Dense>
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace coopdyna {

// One correspondence: a pixel in the camera image and the ground point (metres) it shows.
struct PointPair {
    Eigen::Vector2d image;
    Eigen::Vector2d ground;
};

// Degenerate or inconsistent calibration input; the message names the problem and the points.
class CalibrationError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

enum class FitMethod { LeastSquares, Ransac };

struct CalibrationOptions {
    FitMethod method = FitMethod::LeastSquares; // RANSAC only applies with more than 4 points
    double ransacThresholdPx = 3.0;             // reprojection error (pixels) that counts as inlier
};

inline constexpr int kMaxCalibrationPoints = 10000;

struct Calibration {
    // image -> ground, normalised so that H(2,2) = 1 where possible. With a lens model, "image" is
    // the undistorted image (the lens's camera matrix).
    PlaneHomography homography;
    std::vector<PointPair> pairs; // the input (raw clicked pixels), in its order
    // per pair: |H^-1(ground) - image| in pixels (undistorted pixels when there is a lens model)
    std::vector<double> residualsPx;
    std::vector<bool> inliers; // all true unless RANSAC rejected some
    double rmsPx = 0;          // RMS of the inliers' residuals
    int imageWidth = 0;        // 0 when unknown
    int imageHeight = 0;
    std::optional<CameraIntrinsics> camera; // the lens, when the clicks were undistorted

    // Raw camera pixels -> floor, with the lens undistortion when the calibration has one.
    CameraGroundMap groundMap() const { return {homography, camera}; }
};

// Validates `pairs` and fits the homography. Throws CalibrationError for: fewer than 4 pairs, more
// than kMaxCalibrationPoints, non-finite numbers, duplicate points, three of four collinear (or all
// but one of more points on one line), a failed fit, or a map that folds the floor (the horizon
// line w = 0 passes between the points, so part of the floor would be seen from below).
// With `camera`, the clicked pixels are undistorted (cv::undistortPoints, P = camera matrix) first,
// and every check and the fit use the undistorted points.
Calibration fitCalibration(const std::vector<PointPair>& pairs,
                           const CalibrationOptions& options = {}, int imageWidth = 0,
                           int imageHeight = 0,
                           const std::optional<CameraIntrinsics>& camera = std::nullopt);

// Reprojection residuals (pixels) of `pairs` under an image -> ground homography; with `camera`
// the pairs' pixels are undistorted first and the residuals are in undistorted pixels.
std::vector<double>
reprojectionResidualsPx(const PlaneHomography& h, const std::vector<PointPair>& pairs,
                        const std::optional<CameraIntrinsics>& camera = std::nullopt);

// The ground coordinates of the maze's four outer corners, in the order the operator clicks them:
// the outer corner of cell (0,0), then along +x (row 0's far end), the far corner, then along +y.
std::array<Eigen::Vector2d, 4> mazeOuterCornersGround(const Maze& maze);
std::array<Eigen::Vector2d, 4> mazeOuterCornersGround(int rows, int cols, double cellSide);

} // namespace coopdyna
