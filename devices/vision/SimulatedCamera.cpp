#include "vision/SimulatedCamera.h"

#include "random/Random.h"
#include "vision/HomographyCalibration.h"

#include <cmath>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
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
const Rgb kPlate{235, 235, 235};       // the white plate an ArUco marker is printed on
constexpr double kPlateFraction = 1.5; // plate side / marker side: a 1.5-cell quiet zone
constexpr int kArucoPixelsPerCell = 10;
constexpr int kLensMapStep = 4; // the lens map is computed every 4 pixels and interpolated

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

std::vector<std::pair<cv::Vec3d, cv::Vec3d>> chessboardCalibrationPoses(const ChessboardSpec& board,
                                                                        int width, int height,
                                                                        double f, int count) {
    std::vector<std::pair<cv::Vec3d, cv::Vec3d>> out;
    const double s = board.squareM;
    const double depth = (board.cols + 1) * s * f / (0.45 * width);
    const cv::Vec3d centreOnBoard((board.cols - 1) * s / 2, (board.rows - 1) * s / 2, 0);
    for (int i = 0; i < count; ++i) {
        const int cell = i % 10; // 9 grid places, then the centre again
        const double u = cell < 9 ? (0.25 + 0.25 * (cell % 3)) * width : 0.5 * width;
        const double v = cell < 9 ? (0.3 + 0.2 * (cell / 3)) * height : 0.5 * height;
        const cv::Vec3d rvec(0.42 * std::sin(1.3 * i + 0.4), 0.42 * std::cos(1.7 * i + 0.2),
                             0.25 * std::sin(0.9 * i));
        cv::Matx33d r;
        cv::Rodrigues(rvec, r);
        const double z = depth * (1 + 0.12 * std::sin(2.1 * i));
        const cv::Vec3d ray((u - (width - 1) / 2.0) / f * z, (v - (height - 1) / 2.0) / f * z, z);
        out.emplace_back(rvec, ray - r * centreOnBoard);
    }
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
    canvasGroundToImage_ = options_.groundToImage;
    cv::Size canvas(options_.width, options_.height);
    if (!std::isfinite(options_.lensK1) || !std::isfinite(options_.lensK2) ||
        std::abs(options_.lensK1) > 2 || std::abs(options_.lensK2) > 2 ||
        !(options_.lensFocalPx >= 0 && options_.lensFocalPx < 1e5))
        throw std::invalid_argument("simulated camera: lens k1, k2 must be within +-2 and the "
                                    "focal length in [0, 1e5) pixels");
    if (options_.lensK1 != 0 || options_.lensK2 != 0) {
        CameraIntrinsics lens;
        const double f = options_.lensFocalPx > 0 ? options_.lensFocalPx : 0.72 * options_.width;
        lens.cameraMatrix << f, 0, (options_.width - 1) / 2.0, 0, f, (options_.height - 1) / 2.0, 0,
            0, 1;
        lens.distCoeffs = {options_.lensK1, options_.lensK2, 0, 0, 0};
        lens.imageWidth = options_.width;
        lens.imageHeight = options_.height;
        // Where each frame pixel looks in the ideal view: undistorted on a coarse grid (the map
        // is smooth: linear interpolation between grid points is good to 0.01 pixel).
        const int gw = options_.width / kLensMapStep + 2, gh = options_.height / kLensMapStep + 2;
        std::vector<Eigen::Vector2d> grid;
        grid.reserve(static_cast<std::size_t>(gw * gh));
        for (int j = 0; j < gh; ++j)
            for (int i = 0; i < gw; ++i)
                grid.emplace_back(i * kLensMapStep, j * kLensMapStep);
        const std::vector<Eigen::Vector2d> ideal = lens.undistort(grid);
        cv::Mat coarseX(gh, gw, CV_32F), coarseY(gh, gw, CV_32F);
        double minX = 1e18, minY = 1e18, maxX = -1e18, maxY = -1e18;
        for (int j = 0; j < gh; ++j)
            for (int i = 0; i < gw; ++i) {
                const Eigen::Vector2d& p = ideal[static_cast<std::size_t>(j * gw + i)];
                coarseX.at<float>(j, i) = static_cast<float>(p.x());
                coarseY.at<float>(j, i) = static_cast<float>(p.y());
                minX = std::min(minX, p.x());
                maxX = std::max(maxX, p.x());
                minY = std::min(minY, p.y());
                maxY = std::max(maxY, p.y());
            }
        if (!(maxX - minX < 4.0 * options_.width && maxY - minY < 4.0 * options_.height))
            throw std::invalid_argument("simulated camera: the lens folds the image (k1, k2 too "
                                        "strong for this focal length)");
        // Sample the coarse map at every frame pixel: frame pixel (u, v) is coarse (u/4, v/4).
        cv::Mat mapX(options_.height, options_.width, CV_32F),
            mapY(options_.height, options_.width, CV_32F);
        cv::Mat gx(options_.height, options_.width, CV_32F),
            gy(options_.height, options_.width, CV_32F);
        for (int v = 0; v < options_.height; ++v)
            for (int u = 0; u < options_.width; ++u) {
                gx.at<float>(v, u) = static_cast<float>(u) / kLensMapStep;
                gy.at<float>(v, u) = static_cast<float>(v) / kLensMapStep;
            }
        cv::remap(coarseX, mapX, gx, gy, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
        cv::remap(coarseY, mapY, gx, gy, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
        canvasOffset_ = cv::Point(static_cast<int>(std::floor(minX)) - 2,
                                  static_cast<int>(std::floor(minY)) - 2);
        canvas = cv::Size(static_cast<int>(std::ceil(maxX)) + 3 - canvasOffset_.x,
                          static_cast<int>(std::ceil(maxY)) + 3 - canvasOffset_.y);
        mapX -= canvasOffset_.x;
        mapY -= canvasOffset_.y;
        cv::convertMaps(mapX, mapY, lensMap1_, lensMap2_, CV_16SC2);
        Eigen::Matrix3d shift = Eigen::Matrix3d::Identity();
        shift(0, 2) = -canvasOffset_.x;
        shift(1, 2) = -canvasOffset_.y;
        canvasGroundToImage_ = shift * options_.groundToImage;
        lens_ = lens;
    }
    if (markers_.usesAruco()) {
        const auto info = arucoDictionaryByName(markers_.marker.arucoDictionary);
        if (!info)
            throw std::invalid_argument("simulated camera: unknown ArUco dictionary '" +
                                        markers_.marker.arucoDictionary + "'");
        const cv::Ptr<cv::aruco::Dictionary> dictionary =
            cv::aruco::getPredefinedDictionary(info->cvId);
        const int cells = dictionary->markerSize + 2;
        for (const RobotMarker& r : markers_.robots) {
            if (r.arucoId < 0 || r.arucoId >= info->markers)
                throw std::invalid_argument("simulated camera: robot '" + r.name +
                                            "' has an ArUco ID outside the dictionary");
            cv::Mat marker, bordered, bgrMarker;
            cv::aruco::drawMarker(dictionary, r.arucoId, cells * kArucoPixelsPerCell, marker, 1);
            // One white cell around it inside the texture: the black border's outer edge is then
            // interpolated like every other edge.
            cv::copyMakeBorder(marker, bordered, kArucoPixelsPerCell, kArucoPixelsPerCell,
                               kArucoPixelsPerCell, kArucoPixelsPerCell, cv::BORDER_CONSTANT,
                               cv::Scalar(kPlate[0]));
            cv::cvtColor(bordered, bgrMarker, cv::COLOR_GRAY2BGR);
            arucoTextures_.push_back(bgrMarker);
        }
    }

    if (options_.noiseSigma > 0) {
        // Two frames' worth of noise; each frame reads a window at a pseudo-random offset.
        noisePool_ = cv::Mat(1, options_.width * options_.height * 3 * 2, CV_16S);
        cv::RNG rng(mixSeed(options_.seed, 0xC0FFEE));
        rng.fill(noisePool_, cv::RNG::NORMAL, 0.0, options_.noiseSigma);
    }
    background_ = cv::Mat(canvas, CV_8UC3, bgr(kSurround));
    const auto quad = [&](double x0, double y0, double x1, double y1, const Rgb& rgb) {
        std::vector<cv::Point> pts;
        for (const auto& g : {Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y0),
                              Eigen::Vector2d(x1, y1), Eigen::Vector2d(x0, y1)}) {
            const auto p = PlaneHomography::apply(canvasGroundToImage_, g);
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
            canvasGroundToImage_, centre + radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
        if (!p || !p->allFinite() || p->cwiseAbs().maxCoeff() > 1e5) return;
        pts.push_back(subPixel(*p));
    }
    cv::fillConvexPoly(image, pts, bgr(rgb), cv::LINE_AA, kShift);
}

void SimulatedCamera::drawAruco(cv::Mat& canvas, std::size_t robot, const GroundPose& pose) const {
    const double side = markers_.marker.arucoSide;
    const Eigen::Vector2d c(pose.x, pose.y), ax(std::cos(pose.heading), std::sin(pose.heading)),
        ay(-ax.y(), ax.x());
    // The white plate, then the marker warped onto it. The texture's left-to-right axis is the
    // heading, so its corner 0 -> 1 edge points where the robot drives.
    std::vector<cv::Point> plate;
    for (const auto& [sx, sy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        const auto p = PlaneHomography::apply(canvasGroundToImage_,
                                              c + kPlateFraction * side / 2 * (sx * ax + sy * ay));
        if (!p || !p->allFinite() || p->cwiseAbs().maxCoeff() > 1e5) return;
        plate.push_back(subPixel(*p));
    }
    cv::fillConvexPoly(canvas, plate, bgr(kPlate), cv::LINE_AA, kShift);
    const cv::Mat& texture = arucoTextures_[robot];
    const int cellsWithBorder = texture.cols / kArucoPixelsPerCell; // marker cells + 2 white
    const double cell = side / (cellsWithBorder - 2);
    const double k = cell / kArucoPixelsPerCell; // metres per texture pixel
    const double o = 0.5 * k - cell * cellsWithBorder / 2;
    Eigen::Matrix3d local; // texture pixel (centre at integers) -> marker frame (metres)
    local << k, 0, o, 0, k, o, 0, 0, 1;
    Eigen::Matrix3d place; // marker frame -> floor
    place << ax.x(), ay.x(), c.x(), ax.y(), ay.y(), c.y(), 0, 0, 1;
    const Eigen::Matrix3d toCanvas = canvasGroundToImage_ * place * local;
    double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
    for (const auto& corner :
         {Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(texture.cols - 0.5, -0.5),
          Eigen::Vector2d(texture.cols - 0.5, texture.rows - 0.5),
          Eigen::Vector2d(-0.5, texture.rows - 0.5)}) {
        const auto p = PlaneHomography::apply(toCanvas, corner);
        if (!p || !p->allFinite()) return;
        x0 = std::min(x0, p->x());
        y0 = std::min(y0, p->y());
        x1 = std::max(x1, p->x());
        y1 = std::max(y1, p->y());
    }
    const cv::Rect roi =
        cv::Rect(static_cast<int>(std::floor(x0)), static_cast<int>(std::floor(y0)),
                 static_cast<int>(std::ceil(x1 - x0)) + 2,
                 static_cast<int>(std::ceil(y1 - y0)) + 2) &
        cv::Rect(0, 0, canvas.cols, canvas.rows);
    if (roi.area() <= 0) return;
    Eigen::Matrix3d shift = Eigen::Matrix3d::Identity();
    shift(0, 2) = -roi.x;
    shift(1, 2) = -roi.y;
    const Eigen::Matrix3d m = shift * toCanvas;
    cv::Matx33d cvM;
    for (int r = 0; r < 3; ++r)
        for (int col = 0; col < 3; ++col)
            cvM(r, col) = m(r, col);
    cv::Mat target = canvas(roi);
    cv::warpPerspective(texture, target, cvM, roi.size(), cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
}

cv::Mat SimulatedCamera::render(const std::vector<GroundPose>& poses, double t) const {
    cv::Mat canvas = background_.clone();
    const MarkerGeometry& m = markers_.marker;
    const std::size_t n = std::min(poses.size(), markers_.robots.size());
    for (std::size_t i = 0; i < n; ++i) {
        const GroundPose& p = poses[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.heading)) continue;
        if (markers_.usesAruco()) {
            drawAruco(canvas, i, p);
            continue;
        }
        const Eigen::Vector2d c(p.x, p.y);
        drawGroundDisc(canvas, c, m.bodyDiameter / 2, markers_.robots[i].bodyRgb);
        drawGroundDisc(
            canvas, c + m.frontOffset * Eigen::Vector2d(std::cos(p.heading), std::sin(p.heading)),
            m.frontDiameter / 2, markers_.robots[i].frontRgb);
    }
    return finish(canvas, t);
}

cv::Mat SimulatedCamera::renderChessboard(const ChessboardSpec& board, const cv::Vec3d& rvec,
                                          const cv::Vec3d& tvec, double t) const {
    Eigen::Matrix3d k;
    if (lens_) {
        k = lens_->cameraMatrix;
    } else {
        const double f = options_.lensFocalPx > 0 ? options_.lensFocalPx : 0.72 * options_.width;
        k << f, 0, (options_.width - 1) / 2.0, 0, f, (options_.height - 1) / 2.0, 0, 0, 1;
    }
    cv::Matx33d r;
    cv::Rodrigues(rvec, r);
    Eigen::Matrix3d rt; // board plane (x, y, 1) -> camera frame: [r1 r2 t]
    rt << r(0, 0), r(0, 1), tvec[0], r(1, 0), r(1, 1), tvec[1], r(2, 0), r(2, 1), tvec[2];
    Eigen::Matrix3d shift = Eigen::Matrix3d::Identity();
    shift(0, 2) = -canvasOffset_.x;
    shift(1, 2) = -canvasOffset_.y;
    const Eigen::Matrix3d toCanvas = shift * k * rt;
    cv::Mat canvas(background_.size(), CV_8UC3, bgr(kSurround));
    const double s = board.squareM;
    const auto quad = [&](double x0, double y0, double x1, double y1, const Rgb& rgb) {
        std::vector<cv::Point> pts;
        for (const auto& g : {Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y0),
                              Eigen::Vector2d(x1, y1), Eigen::Vector2d(x0, y1)}) {
            const Eigen::Vector3d q = toCanvas * g.homogeneous();
            if (!(q.z() > 1e-9)) return; // behind the camera
            const Eigen::Vector2d p = q.hnormalized();
            if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1e5) return;
            pts.push_back(subPixel(p));
        }
        cv::fillConvexPoly(canvas, pts, bgr(rgb), cv::LINE_AA, kShift);
    };
    // White card with a square's margin around the squares; squares (i, j) for i = -1..cols-1.
    quad(-2 * s, -2 * s, (board.cols + 1) * s, (board.rows + 1) * s, Rgb{230, 230, 230});
    for (int j = -1; j < board.rows; ++j)
        for (int i = -1; i < board.cols; ++i)
            if ((i + j) % 2 == 0) quad(i * s, j * s, (i + 1) * s, (j + 1) * s, Rgb{25, 25, 25});
    return finish(canvas, t);
}

cv::Mat SimulatedCamera::finish(const cv::Mat& canvas, double t) const {
    cv::Mat image;
    if (lens_)
        cv::remap(canvas, image, lensMap1_, lensMap2_, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                  bgr(kSurround));
    else
        image = canvas;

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
