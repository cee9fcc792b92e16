#include "vision/SimulatedCamera.h"

#include "random/Random.h"
#include "vision/HomographyCalibration.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace coopdyna {

namespace {

// Sub-pixel drawing: OpenCV draws with coordinates in 1/16 pixel when given shift = 4.
constexpr int kShift = 4;
constexpr double kSubPixel = 1 << kShift;
constexpr int kCirclePoints = 64;
constexpr double kGainScale = 128; // fixed-point lighting gains: 128 is 1.0

const Rgb kFloor{215, 215, 208};
const Rgb kSurround{105, 100, 95};
const Rgb kObstacle{22, 22, 22};
const Rgb kGridLine{80, 80, 80};
constexpr double kGridLineWidthM = 0.004;

cv::Scalar bgr(const Rgb& c) {
    return cv::Scalar(c[2], c[1], c[0]);
}

cv::Point subPixel(const Eigen::Vector2d& p) {
    return {static_cast<int>(std::lround(p.x() * kSubPixel)),
            static_cast<int>(std::lround(p.y() * kSubPixel))};
}

} // namespace

Eigen::Matrix3d overheadGroundToImage(const Maze& maze, int width, int height, double tilt,
                                      double margin) {
    const auto corners = mazeOuterCornersGround(maze);
    const double gw = maze.cols() * maze.cellSide(), gh = maze.rows() * maze.cellSide();
    const double availW = width * (1 - 2 * margin), availH = height * (1 - 2 * margin);
    const double scale = std::min(availW / gw, availH / gh); // pixels per metre at the near edge
    const double nearW = gw * scale, farW = nearW * (1 - tilt), depth = gh * scale * (1 - tilt / 2);
    const double cx = width / 2.0, top = (height - depth) / 2.0;
    // Ground corners in click order -> image: far edge (row 0) at the top, narrower.
    const std::vector<cv::Point2f> ground{{float(corners[0].x()), float(corners[0].y())},
                                          {float(corners[1].x()), float(corners[1].y())},
                                          {float(corners[2].x()), float(corners[2].y())},
                                          {float(corners[3].x()), float(corners[3].y())}};
    const std::vector<cv::Point2f> image{{float(cx - farW / 2), float(top)},
                                         {float(cx + farW / 2), float(top)},
                                         {float(cx + nearW / 2), float(top + depth)},
                                         {float(cx - nearW / 2), float(top + depth)}};
    const cv::Mat m = cv::getPerspectiveTransform(ground, image);
    Eigen::Matrix3d out;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            out(r, c) = m.at<double>(r, c);
    return out;
}

SimulatedCamera::SimulatedCamera(Maze maze, RobotMarkerConfig markers,
                                 SimulatedCameraOptions options)
    : maze_(std::move(maze)), markers_(std::move(markers)), options_(options) {
    if (options_.width < 16 || options_.height < 16 || options_.width > 8192 ||
        options_.height > 8192)
        throw std::invalid_argument(
            "simulated camera: image size must be 16..8192 pixels per side");
    if (!(options_.frameRate > 0 && options_.frameRate <= 1000))
        throw std::invalid_argument("simulated camera: frame rate must be in (0, 1000]");
    if (!(options_.noiseSigma >= 0) ||
        !(options_.lightingAmplitude >= 0 && options_.lightingAmplitude < 1) ||
        !(options_.lightingPeriodS > 0))
        throw std::invalid_argument(
            "simulated camera: noise, lighting amplitude (< 1) or period out of range");
    if (options_.groundToImage.isIdentity())
        options_.groundToImage = overheadGroundToImage(maze_, options_.width, options_.height);
    const double det = options_.groundToImage.determinant();
    if (!options_.groundToImage.allFinite() || std::abs(det) < 1e-12)
        throw std::invalid_argument("simulated camera: the ground -> image homography is singular");
    homography_ = PlaneHomography(options_.groundToImage.inverse());

    if (options_.noiseSigma > 0) {
        // Two frames' worth of noise; each frame reads a window at a pseudo-random offset.
        noisePool_ = cv::Mat(1, options_.width * options_.height * 3 * 2, CV_16S);
        cv::RNG rng(mixSeed(options_.seed, 0xC0FFEE));
        rng.fill(noisePool_, cv::RNG::NORMAL, 0.0, options_.noiseSigma);
    }
    background_ = cv::Mat(options_.height, options_.width, CV_8UC3, bgr(kSurround));
    const auto quad = [&](double x0, double y0, double x1, double y1, const Rgb& rgb) {
        std::vector<cv::Point> pts;
        for (const auto& g : {Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y0),
                              Eigen::Vector2d(x1, y1), Eigen::Vector2d(x0, y1)}) {
            const auto p = PlaneHomography::apply(options_.groundToImage, g);
            if (!p) return;
            pts.push_back(subPixel(*p));
        }
        cv::fillConvexPoly(background_, pts, bgr(rgb), cv::LINE_AA, kShift);
    };
    const double s = maze_.cellSide();
    quad(0, 0, maze_.cols() * s, maze_.rows() * s, kFloor);
    for (int r = 0; r < maze_.rows(); ++r)
        for (int c = 0; c < maze_.cols(); ++c)
            if (maze_.isObstacle({r, c})) quad(c * s, r * s, (c + 1) * s, (r + 1) * s, kObstacle);
    const double half = kGridLineWidthM / 2;
    for (int r = 0; r <= maze_.rows(); ++r)
        quad(-half, r * s - half, maze_.cols() * s + half, r * s + half, kGridLine);
    for (int c = 0; c <= maze_.cols(); ++c)
        quad(c * s - half, -half, c * s + half, maze_.rows() * s + half, kGridLine);
}

double SimulatedCamera::lightingGain(double t) const {
    return 1 + options_.lightingAmplitude * std::sin(2 * M_PI * t / options_.lightingPeriodS);
}

void SimulatedCamera::drawGroundDisc(cv::Mat& image, const Eigen::Vector2d& centre, double radius,
                                     const Rgb& rgb) const {
    // The disc's outline projected point by point: under perspective a circle becomes a conic, and
    // drawing it exactly keeps the rendered centroid honest for the tracker's accuracy tests.
    std::vector<cv::Point> pts;
    pts.reserve(kCirclePoints);
    for (int i = 0; i < kCirclePoints; ++i) {
        const double a = 2 * M_PI * i / kCirclePoints;
        const auto p = PlaneHomography::apply(
            options_.groundToImage, centre + radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
        if (!p || !p->allFinite() || p->cwiseAbs().maxCoeff() > 1e5) return;
        pts.push_back(subPixel(*p));
    }
    cv::fillConvexPoly(image, pts, bgr(rgb), cv::LINE_AA, kShift);
}

cv::Mat SimulatedCamera::render(const std::vector<GroundPose>& poses, double t) const {
    cv::Mat image = background_.clone();
    const MarkerGeometry& m = markers_.marker;
    const std::size_t n = std::min(poses.size(), markers_.robots.size());
    for (std::size_t i = 0; i < n; ++i) {
        const GroundPose& p = poses[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.heading)) continue;
        const Eigen::Vector2d c(p.x, p.y);
        drawGroundDisc(image, c, m.bodyDiameter / 2, markers_.robots[i].bodyRgb);
        drawGroundDisc(
            image, c + m.frontOffset * Eigen::Vector2d(std::cos(p.heading), std::sin(p.heading)),
            m.frontDiameter / 2, markers_.robots[i].frontRgb);
    }

    // Lighting: a global gain times a left-right gradient, both drifting slowly with time, applied
    // as an 8-bit multiply (saturating: bright light clips like a real sensor).
    const double phase = 2 * M_PI * t / options_.lightingPeriodS;
    const double gain = lightingGain(t);
    const double gradient = options_.gradientAmplitude * std::cos(phase);
    cv::Mat rowGain(1, options_.width, CV_8UC3);
    for (int u = 0; u < options_.width; ++u) {
        const double g = gain * (1 + gradient * (u / double(options_.width) - 0.5));
        const auto q = cv::saturate_cast<uchar>(g * kGainScale);
        rowGain.at<cv::Vec3b>(0, u) = cv::Vec3b(q, q, q);
    }
    cv::Mat gainMap;
    cv::repeat(rowGain, options_.height, 1, gainMap);
    cv::multiply(image, gainMap, image, 1.0 / kGainScale);
    // Sensor noise: a window of the pre-drawn Gaussian pool at an offset drawn from (seed, frame),
    // so frame k's noise depends on the seed and k alone (and costs one addition, not a fresh
    // draw).
    if (!noisePool_.empty()) {
        const auto frame =
            static_cast<std::uint64_t>(std::llround(std::max(0.0, t) * options_.frameRate));
        const std::size_t frameValues = image.total() * 3;
        const std::size_t offset =
            mixSeed(options_.seed, frame) % (noisePool_.total() - frameValues);
        // A read-only view (cv::Mat has no const-data constructor).
        const cv::Mat noise(image.rows, image.cols, CV_16SC3,
                            const_cast<short*>(noisePool_.ptr<short>()) + offset);
        cv::add(image, noise, image, cv::noArray(), CV_8UC3);
    }
    return image;
}

} // namespace coopdyna
