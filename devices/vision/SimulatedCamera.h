// Renders the arena as an overhead camera sees it: maze floor, robot markers, perspective, noise,
// lighting.
#pragma once

#include "geometry/GroundPose.h"
#include "geometry/PlaneHomography.h"
#include "grid/Maze.h"
#include "vision/RobotMarkerConfig.h"

#include <Eigen/Dense>
#include <cstdint>
#include <opencv2/core.hpp>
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
};

// A ground -> image homography that fits the maze into a width x height image with a margin, seen
// by a camera tilted along y: the far edge (row 0) appears `tilt` narrower than the near edge.
Eigen::Matrix3d overheadGroundToImage(const Maze& maze, int width, int height, double tilt = 0.15,
                                      double margin = 0.06);

class SimulatedCamera {
public:
    // Throws std::invalid_argument for a bad size, frame rate or a singular/degenerate homography.
    SimulatedCamera(Maze maze, RobotMarkerConfig markers, SimulatedCameraOptions options = {});

    // One BGR frame (CV_8UC3) at `timeSeconds`; poses[i] is the pose of markers.robots[i] (fewer
    // poses: the remaining robots are absent). Deterministic: the same inputs give the same image.
    cv::Mat render(const std::vector<GroundPose>& poses, double timeSeconds) const;

    // The image -> ground map of this camera: the exact calibration a tracker should use.
    const PlaneHomography& homography() const { return homography_; }
    const SimulatedCameraOptions& options() const { return options_; }
    const Maze& maze() const { return maze_; }
    const RobotMarkerConfig& markers() const { return markers_; }

    // The global lighting gain at time t (1 +- lightingAmplitude).
    double lightingGain(double timeSeconds) const;

private:
    void drawGroundDisc(cv::Mat& image, const Eigen::Vector2d& centre, double radius,
                        const Rgb& rgb) const;

    Maze maze_;
    RobotMarkerConfig markers_;
    SimulatedCameraOptions options_;
    PlaneHomography homography_;
    cv::Mat background_; // floor, obstacles and grid lines, before lighting and noise
    cv::Mat noisePool_;  // CV_16S Gaussian samples, drawn once from the seed
};

} // namespace coopdyna
