#include "vision/HomographyCalibration.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace coopdyna {

namespace {

// Two clicks closer than this (pixels) are the same point; two ground points closer than this
// (metres) likewise. A point whose distance from a line is below kCollinearFraction of the spread
// of the points counts as on the line: clicks are accurate to about a pixel, so a nearly flat
// triangle gives an ill-conditioned fit even when it is not exactly flat.
constexpr double kDuplicateImagePx = 0.5;
constexpr double kDuplicateGroundM = 1e-4;
constexpr double kCollinearFraction = 0.01;

std::string pairName(std::size_t i) {
    return "point " + std::to_string(i + 1);
}

using Points = std::vector<Eigen::Vector2d>;

double spread(const Points& p) {
    Eigen::Vector2d lo = p.front(), hi = p.front();
    for (const auto& q : p) {
        lo = lo.cwiseMin(q);
        hi = hi.cwiseMax(q);
    }
    return (hi - lo).norm();
}

// Distance of `c` from the line through `a` and `b` (a != b).
double lineDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
    const Eigen::Vector2d d = b - a;
    return std::abs(d.x() * (c.y() - a.y()) - d.y() * (c.x() - a.x())) / d.norm();
}

// Throws if the points leave no four in general position. With exactly 4 points that means three
// collinear. With more, the only such configurations (no duplicates) are "all on one line" and "all
// but one on one line"; that line contains at least two of the first three points, so it is one of
// the three lines through them.
void requireGeneralPosition(const Points& p, const char* space) {
    const double tol = kCollinearFraction * spread(p);
    const std::size_t n = p.size();
    if (n == 4) {
        for (std::size_t skip = 0; skip < 4; ++skip) {
            std::array<std::size_t, 3> t{};
            std::size_t k = 0;
            for (std::size_t i = 0; i < 4; ++i)
                if (i != skip) t[k++] = i;
            // The distance of each vertex from the opposite side; the smallest decides.
            const double d = std::min({lineDistance(p[t[0]], p[t[1]], p[t[2]]),
                                       lineDistance(p[t[1]], p[t[2]], p[t[0]]),
                                       lineDistance(p[t[2]], p[t[0]], p[t[1]])});
            if (d <= tol)
                throw CalibrationError(std::string(space) + " points " + std::to_string(t[0] + 1) +
                                       ", " + std::to_string(t[1] + 1) + " and " +
                                       std::to_string(t[2] + 1) +
                                       " are collinear: no homography can be fitted");
        }
        return;
    }
    const std::array<std::pair<std::size_t, std::size_t>, 3> lines{{{0, 1}, {0, 2}, {1, 2}}};
    for (const auto& [a, b] : lines) {
        std::size_t on = 0;
        for (const auto& q : p)
            if (lineDistance(p[a], p[b], q) <= tol) ++on;
        if (on + 1 >= n)
            throw CalibrationError(std::string(space) + " points: " + std::to_string(on) + " of " +
                                   std::to_string(n) +
                                   " lie on one line, so no four are in general position");
    }
}

void requireDistinct(const Points& p, double tol, const char* space) {
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j)
            if ((p[i] - p[j]).norm() < tol)
                throw CalibrationError(pairName(i) + " and " + pairName(j) + " have the same " +
                                       space + " point");
}

std::vector<cv::Point2d> toCv(const Points& p) {
    std::vector<cv::Point2d> out;
    out.reserve(p.size());
    for (const auto& q : p)
        out.emplace_back(q.x(), q.y());
    return out;
}

} // namespace

std::vector<double> reprojectionResidualsPx(const PlaneHomography& h,
                                            const std::vector<PointPair>& pairs,
                                            const std::optional<CameraIntrinsics>& camera) {
    std::vector<Eigen::Vector2d> pixels;
    pixels.reserve(pairs.size());
    for (const auto& pr : pairs)
        pixels.push_back(pr.image);
    if (camera) pixels = camera->undistort(pixels);
    std::vector<double> out;
    out.reserve(pairs.size());
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        const auto image = h.toImage(pairs[i].ground);
        out.push_back(image ? (*image - pixels[i]).norm()
                            : std::numeric_limits<double>::infinity());
    }
    return out;
}

Calibration fitCalibration(const std::vector<PointPair>& pairs, const CalibrationOptions& options,
                           int imageWidth, int imageHeight,
                           const std::optional<CameraIntrinsics>& camera) {
    const std::size_t n = pairs.size();
    if (n < 4) throw CalibrationError("need at least 4 point pairs, got " + std::to_string(n));
    if (n > static_cast<std::size_t>(kMaxCalibrationPoints))
        throw CalibrationError("too many point pairs (" + std::to_string(n) + "; at most " +
                               std::to_string(kMaxCalibrationPoints) + ")");
    Points image, ground;
    for (std::size_t i = 0; i < n; ++i) {
        if (!pairs[i].image.allFinite() || !pairs[i].ground.allFinite())
            throw CalibrationError(pairName(i) + " has a non-finite coordinate");
        image.push_back(pairs[i].image);
        ground.push_back(pairs[i].ground);
    }
    // The homography holds between the floor and the undistorted image.
    if (camera) image = camera->undistort(image);
    requireDistinct(image, kDuplicateImagePx, "image");
    requireDistinct(ground, kDuplicateGroundM, "ground");
    requireGeneralPosition(image, "image");
    requireGeneralPosition(ground, "ground");

    // Fit ground -> image so that the least-squares error and the RANSAC threshold are in pixels,
    // the unit the operator clicks in; the inverse is the image -> ground map of eq. (2).
    const bool ransac = options.method == FitMethod::Ransac && n > 4;
    cv::Mat mask;
    const cv::Mat g2i = cv::findHomography(toCv(ground), toCv(image), ransac ? cv::RANSAC : 0,
                                           options.ransacThresholdPx, mask);
    if (g2i.empty()) throw CalibrationError("the homography fit failed (degenerate point set)");
    Eigen::Matrix3d groundToImage;
    cv::cv2eigen(g2i, groundToImage);
    if (!groundToImage.allFinite() || std::abs(groundToImage.determinant()) < 1e-300)
        throw CalibrationError("the fitted homography is singular");
    Eigen::Matrix3d h = groundToImage.inverse();
    if (std::abs(h(2, 2)) > 1e-12) h /= h(2, 2);
    if (!h.allFinite()) throw CalibrationError("the fitted homography is singular");

    // A projective map keeps the floor unfolded only on one side of its horizon line (w = 0): every
    // point must have the same sign of w, else the clicks are in an impossible order.
    int positive = 0, negative = 0;
    for (const auto& q : image) {
        const double w = (h * q.homogeneous()).z();
        (w > 0 ? positive : negative) += 1;
    }
    if (positive > 0 && negative > 0)
        throw CalibrationError(
            "the homography folds the floor (" + std::to_string(std::min(positive, negative)) +
            " of " + std::to_string(n) +
            " points lie beyond its horizon): are the points in matching order?");

    Calibration out;
    out.homography = PlaneHomography(h);
    out.pairs = pairs;
    out.camera = camera;
    out.residualsPx = reprojectionResidualsPx(out.homography, pairs, camera);
    out.inliers.assign(n, true);
    if (ransac && !mask.empty())
        for (std::size_t i = 0; i < n; ++i)
            out.inliers[i] = mask.at<uchar>(static_cast<int>(i)) != 0;
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < n; ++i)
        if (out.inliers[i]) {
            sum += out.residualsPx[i] * out.residualsPx[i];
            ++count;
        }
    if (count < 4) throw CalibrationError("RANSAC kept fewer than 4 points");
    out.rmsPx = std::sqrt(sum / static_cast<double>(count));
    out.imageWidth = imageWidth;
    out.imageHeight = imageHeight;
    return out;
}

std::array<Eigen::Vector2d, 4> mazeOuterCornersGround(int rows, int cols, double cellSide) {
    const double w = cols * cellSide, d = rows * cellSide;
    return {Eigen::Vector2d(0, 0), Eigen::Vector2d(w, 0), Eigen::Vector2d(w, d),
            Eigen::Vector2d(0, d)};
}

std::array<Eigen::Vector2d, 4> mazeOuterCornersGround(const Maze& maze) {
    return mazeOuterCornersGround(maze.rows(), maze.cols(), maze.cellSide());
}

} // namespace coopdyna
