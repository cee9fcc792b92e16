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
    // Floor metres -> raw camera pixels.
    std::optional<Eigen::Vector2d> toImage(const Eigen::Vector2d& ground) const {
        const auto ideal = h_.toImage(ground);
        if (!ideal || !lens_) return ideal;
        return lens_->distort(*ideal);
    }

    const PlaneHomography& homography() const { return h_; }
    const std::optional<CameraIntrinsics>& lens() const { return lens_; }

private:
    PlaneHomography h_;
    std::optional<CameraIntrinsics> lens_;
};

} // namespace coopdyna
