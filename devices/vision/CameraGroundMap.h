// The whole image -> floor map of a calibrated camera: the lens undistortion (when the lens is
// known) followed by the ground-plane homography of eq. (2).
#pragma once

#include "geometry/PlaneHomography.h"
#include "vision/CameraIntrinsics.h"

#include <Eigen/Dense>
#include <optional>
#include <vector>

namespace coopdyna {

class CameraGroundMap {
public:
    CameraGroundMap() = default;
    // No lens model: raw pixels go straight through `imageToGround` (calibration files without
    // intrinsics, the simulated camera without a lens).
    CameraGroundMap(PlaneHomography imageToGround) // NOLINT: implicit on purpose
        : h_(std::move(imageToGround)) {}
    // `imageToGround` maps undistorted pixels (camera matrix of `lens`) to the floor.
    CameraGroundMap(PlaneHomography imageToGround, std::optional<CameraIntrinsics> lens)
        : h_(std::move(imageToGround)), lens_(std::move(lens)) {}

    // Raw camera pixels -> floor metres; nullopt on the horizon.
    std::optional<Eigen::Vector2d> toGround(const Eigen::Vector2d& rawPixel) const {
        return h_.toGround(lens_ ? lens_->undistort(rawPixel) : rawPixel);
    }
    std::vector<std::optional<Eigen::Vector2d>>
    toGround(const std::vector<Eigen::Vector2d>& rawPixels) const {
        std::vector<std::optional<Eigen::Vector2d>> out;
        out.reserve(rawPixels.size());
        for (const auto& p : lens_ ? lens_->undistort(rawPixels) : rawPixels)
            out.push_back(h_.toGround(p));
        return out;
    }
    // Floor metres -> raw camera pixels: the homography's inverse gives the undistorted pixel,
    // then the lens (when known) bends it where the camera sees it (cv::projectPoints of the
    // normalised ray K^-1 p with zero pose and the distortion coefficients). Without a lens, the
    // plain homography. nullopt on the horizon. This is the one floor -> image map the GUI
    // overlay draws through; a straight floor line comes out curved, so callers sample it.
    std::optional<Eigen::Vector2d> toImage(const Eigen::Vector2d& ground) const {
        return toImage(std::vector<Eigen::Vector2d>{ground}).front();
    }
    // Many points at once (one cv::projectPoints call).
    std::vector<std::optional<Eigen::Vector2d>>
    toImage(const std::vector<Eigen::Vector2d>& ground) const {
        std::vector<std::optional<Eigen::Vector2d>> out;
        out.reserve(ground.size());
        std::vector<Eigen::Vector2d> ideal;
        ideal.reserve(ground.size());
        for (const auto& g : ground) {
            out.push_back(h_.toImage(g));
            if (out.back()) ideal.push_back(*out.back());
        }
        if (!lens_ || ideal.empty()) return out;
        const std::vector<Eigen::Vector2d> raw = lens_->distort(ideal);
        std::size_t k = 0;
        for (auto& p : out)
            if (p) p = raw[k++];
        return out;
    }

    const PlaneHomography& homography() const { return h_; }
    const std::optional<CameraIntrinsics>& lens() const { return lens_; }

private:
    PlaneHomography h_;
    std::optional<CameraIntrinsics> lens_;
};

} // namespace coopdyna
