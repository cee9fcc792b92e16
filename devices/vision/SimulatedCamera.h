// Renders the arena as an overhead camera sees it: maze floor, robot markers (colour discs or
// ArUco), perspective, lens distortion, noise, lighting.
#pragma once

#include "geometry/GroundPose.h"
#include "geometry/PlaneHomography.h"
#include "grid/Maze.h"
#include "vision/CameraGroundMap.h"
#include "vision/CameraIntrinsics.h"
#include "vision/LensCalibration.h"
#include "vision/RobotMarkerConfig.h"

#include <Eigen/Dense>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <utility>
#include <vector>

namespace coopdyna {

struct SimulatedCameraOptions {
    int width = 1280;
    int height = 720;
    // Ground (metres) -> image (pixels). Identity means "derive with overheadGroundToImage()".
    Eigen::Matrix3d groundToImage = Eigen::Matrix3d::Identity();
    double noiseSigma = 4.0;        // Gaussian sensor noise, grey levels per channel
    double lightingAmplitude = 0.2; // global gain varies in 1 +- amplitude ...
    double lightingPeriodS = 40.0;  // ... over this period (slow: clouds, lamps warming up)
    double gradientAmplitude = 0.1; // a left-right gain difference that drifts with the same period
    double frameRate = 30.0;        // frames per second of the frame source
    std::uint64_t seed = 1;         // noise of frame k depends only on (seed, k)
    // The lens: OpenCV's radial distortion k1, k2 about the image centre, focal length lensFocalPx
    // (0: 0.72 x width, a webcam's ~70 degrees). `groundToImage` is then the ideal (undistorted)
    // view; the frame is that view bent by the lens (rendered, then cv::remap). k1 = k2 = 0: no
    // lens, the pinhole view itself.
    double lensK1 = 0;
    double lensK2 = 0;
    double lensFocalPx = 0;
};

// A ground -> image homography that fits the maze into a width x height image with a margin, seen
// by a camera tilted along y: the far edge (row 0) appears `tilt` narrower than the near edge.
Eigen::Matrix3d overheadGroundToImage(const Maze& maze, int width, int height, double tilt = 0.15,
                                      double margin = 0.06);

// Board poses (rvec, tvec in the camera frame) for a lens calibration with `camera`, as an operator
// would hold the board: its centre on a 3 x 3 grid over the image plus central views, tilted up to
// about 25 degrees about varying axes, spanning about 45 % of the image width. Deterministic.
std::vector<std::pair<cv::Vec3d, cv::Vec3d>> chessboardCalibrationPoses(const ChessboardSpec& board,
                                                                        int width, int height,
                                                                        double focalPx, int count);

class SimulatedCamera {
public:
    // Throws std::invalid_argument for a bad size, frame rate or a singular/degenerate homography.
    SimulatedCamera(Maze maze, RobotMarkerConfig markers, SimulatedCameraOptions options = {});

    // One BGR frame (CV_8UC3) at `timeSeconds`; poses[i] is the pose of markers.robots[i] (fewer
    // poses: the remaining robots are absent). Deterministic: the same inputs give the same image.
    cv::Mat render(const std::vector<GroundPose>& poses, double timeSeconds) const;

    // The ideal (undistorted) image -> ground map of this camera; without a lens, the exact
    // calibration a tracker should use.
    const PlaneHomography& homography() const { return homography_; }
    // The lens (nullopt without one): camera matrix and k1 k2 0 0 0.
    const std::optional<CameraIntrinsics>& lens() const { return lens_; }
    // Raw pixels -> floor, the lens included: the exact calibration with a lens.
    CameraGroundMap groundMap() const { return {homography_, lens_}; }

    // A chessboard held in front of this camera (lens calibration): the board's plane at pose
    // (rvec, tvec) in the camera frame, projected with the lens's camera matrix (or, without a
    // lens, focal length lensFocalPx about the centre), bent by the lens, with this camera's
    // lighting and noise at `timeSeconds`. Inner corner (c, r) lies at (c, r) x square on the
    // board.
    cv::Mat renderChessboard(const ChessboardSpec& board, const cv::Vec3d& rvec,
                             const cv::Vec3d& tvec, double timeSeconds) const;
    const SimulatedCameraOptions& options() const { return options_; }
    const Maze& maze() const { return maze_; }
    const RobotMarkerConfig& markers() const { return markers_; }

    // The global lighting gain at time t (1 +- lightingAmplitude).
    double lightingGain(double timeSeconds) const;

private:
    void drawGroundDisc(cv::Mat& image, const Eigen::Vector2d& centre, double radius,
                        const Rgb& rgb) const;
    void drawAruco(cv::Mat& canvas, std::size_t robot, const GroundPose& pose) const;
    // The ideal canvas -> the frame: lens remap, lighting, noise.
    cv::Mat finish(const cv::Mat& canvas, double timeSeconds) const;

    Maze maze_;
    RobotMarkerConfig markers_;
    SimulatedCameraOptions options_;
    PlaneHomography homography_;
    std::optional<CameraIntrinsics> lens_;
    // Drawing happens on a canvas in ideal pixels shifted by canvasOffset_ (with a lens the frame's
    // corners see beyond the ideal frame); without a lens the canvas is the frame.
    cv::Point canvasOffset_{0, 0};
    Eigen::Matrix3d canvasGroundToImage_ = Eigen::Matrix3d::Identity();
    cv::Mat lensMap1_, lensMap2_;        // cv::remap maps: frame pixel -> canvas pixel
    std::vector<cv::Mat> arucoTextures_; // per robot: its marker with a white quiet zone, BGR
    cv::Mat background_; // floor, obstacles and grid lines (canvas), before lighting and noise
    cv::Mat noisePool_;  // CV_16S Gaussian samples, drawn once from the seed
};

} // namespace coopdyna
