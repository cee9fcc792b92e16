// A plane-to-plane projective map, eq. (2): image pixels <-> ground metres through a 3x3 matrix.
#pragma once

#include <Eigen/Dense>
#include <optional>

namespace coopdyna {

class PlaneHomography {
public:
    PlaneHomography() : h_(Eigen::Matrix3d::Identity()), inverse_(Eigen::Matrix3d::Identity()) {}
    // `imageToGround` maps homogeneous image points to homogeneous ground points.
    explicit PlaneHomography(const Eigen::Matrix3d& imageToGround)
        : h_(imageToGround), inverse_(imageToGround.inverse()) {}

    const Eigen::Matrix3d& imageToGround() const { return h_; }
    const Eigen::Matrix3d& groundToImage() const { return inverse_; }

    // nullopt where the point maps to infinity (on the horizon line).
    std::optional<Eigen::Vector2d> toGround(const Eigen::Vector2d& pixel) const {
        return apply(h_, pixel);
    }
    std::optional<Eigen::Vector2d> toImage(const Eigen::Vector2d& ground) const {
        return apply(inverse_, ground);
    }

    static std::optional<Eigen::Vector2d> apply(const Eigen::Matrix3d& m,
                                                const Eigen::Vector2d& p) {
        const Eigen::Vector3d q = m * p.homogeneous();
        if (std::abs(q.z()) < 1e-12) return std::nullopt;
        return q.hnormalized();
    }

private:
    Eigen::Matrix3d h_;
    Eigen::Matrix3d inverse_;
};

} // namespace coopdyna
