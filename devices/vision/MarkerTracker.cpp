#include "vision/MarkerTracker.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace coopdyna {

namespace {

// Components smaller than this (pixels) are sensor noise, not worth an area check.
constexpr int kSpeckleArea = 6;
constexpr double kFrontMinArea = 0.3;
constexpr double kFrontMaxArea = 2.5;

// RobotMarkerConfig names the dictionaries without including the aruco module; the numbers must
// be OpenCV's.
static_assert(cv::aruco::DICT_4X4_50 == 0 && cv::aruco::DICT_5X5_50 == 4 &&
              cv::aruco::DICT_ARUCO_ORIGINAL == 16 && cv::aruco::DICT_APRILTAG_36h11 == 20);

} // namespace

MarkerTracker::~MarkerTracker() = default;
MarkerTracker::MarkerTracker(MarkerTracker&&) noexcept = default;
MarkerTracker& MarkerTracker::operator=(MarkerTracker&&) noexcept = default;

MarkerTracker::MarkerTracker(RobotMarkerConfig config, CameraGroundMap imageToGround,
                             TrackerOptions options)
    : config_(std::move(config)), h_(std::move(imageToGround)), options_(options) {
    tracks_.resize(config_.robots.size());
    if (config_.usesAruco()) {
        const auto info = arucoDictionaryByName(config_.marker.arucoDictionary);
        if (!info)
            throw std::invalid_argument("tracker: unknown ArUco dictionary '" +
                                        config_.marker.arucoDictionary + "'");
        dictionary_ = cv::aruco::getPredefinedDictionary(info->cvId);
        arucoParameters_ = cv::aruco::DetectorParameters::create();
        arucoParameters_->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
        arucoParameters_->cornerRefinementWinSize = 4;
        localParameters_ = cv::aruco::DetectorParameters::create();
        *localParameters_ = *arucoParameters_;
        for (std::size_t i = 0; i < config_.robots.size(); ++i) {
            const int marker = config_.robots[i].arucoId;
            if (marker < 0 || marker >= info->markers)
                throw std::invalid_argument("robot '" + config_.robots[i].name +
                                            "': ArUco ID outside the dictionary");
            if (!robotOfMarker_.emplace(marker, i).second)
                throw std::invalid_argument("robot '" + config_.robots[i].name +
                                            "': ArUco ID used twice");
        }
        arucoSizePx_.assign(config_.robots.size(), 0);
        return;
    }
    if (!(options_.hueToleranceDeg > 0 && options_.hueToleranceDeg < 90))
        throw std::invalid_argument("tracker: hue tolerance must be in (0, 90) degrees");
    const double separation = 2 * options_.hueToleranceDeg;
    const auto band = [&](const Rgb& rgb) {
        const double hue = rgbToHsv(rgb).hueDeg;
        ColourBand b;
        b.hueLo = static_cast<int>(std::floor((hue - options_.hueToleranceDeg) / 2));
        b.hueHi = static_cast<int>(std::ceil((hue + options_.hueToleranceDeg) / 2));
        if (b.hueLo < 0) b.hueLo += 180;
        if (b.hueHi > 179) b.hueHi -= 180;
        return b;
    };
    for (std::size_t i = 0; i < config_.robots.size(); ++i) {
        const RobotMarker& r = config_.robots[i];
        const double bodyHue = rgbToHsv(r.bodyRgb).hueDeg;
        for (std::size_t j = 0; j < config_.robots.size(); ++j) {
            const RobotMarker& o = config_.robots[j];
            if (hueDistanceDeg(bodyHue, rgbToHsv(o.frontRgb).hueDeg) < separation)
                throw std::invalid_argument("robot '" + r.name + "': body hue is within " +
                                            std::to_string(separation) +
                                            " degrees of the front colour of '" + o.name + "'");
            if (j > i && hueDistanceDeg(bodyHue, rgbToHsv(o.bodyRgb).hueDeg) < separation)
                throw std::invalid_argument(
                    "robots '" + r.name + "' and '" + o.name + "': body hues closer than " +
                    std::to_string(separation) + " degrees cannot be told apart");
        }
        bodyBands_.push_back(band(r.bodyRgb));
        frontBands_.push_back(band(r.frontRgb));
    }
}

void MarkerTracker::reset() {
    tracks_.assign(config_.robots.size(), Track{});
}

std::vector<RobotObservation> MarkerTracker::trackAruco(const cv::Mat& bgr, double t) {
    const cv::Rect frameRect(0, 0, bgr.cols, bgr.rows);
    // Per robot: the marker's four corners (frame pixels), when seen.
    std::vector<std::optional<std::array<Eigen::Vector2d, 4>>> seen(config_.robots.size());
    const auto detect = [&](const cv::Rect& roi, std::optional<std::size_t> only) {
        std::vector<std::vector<cv::Point2f>> corners;
        std::vector<int> ids;
        cv::Mat grey;
        cv::cvtColor(bgr(roi), grey, cv::COLOR_BGR2GRAY);
        if (only) {
            // Near a known marker its size is known: one adaptive-threshold window of about two
            // cells instead of OpenCV's three (3, 13, 23 pixels), the main cost of a detection.
            const int cells = dictionary_->markerSize + 2;
            const int window =
                std::clamp(static_cast<int>(2.5 * arucoSizePx_[*only] / cells) | 1, 5, 41);
            localParameters_->adaptiveThreshWinSizeMin = window;
            localParameters_->adaptiveThreshWinSizeMax = window;
        }
        cv::aruco::detectMarkers(grey, dictionary_, corners, ids,
                                 only ? localParameters_ : arucoParameters_);
        for (std::size_t k = 0; k < ids.size(); ++k) {
            const auto robot = robotOfMarker_.find(ids[k]); // unknown IDs are ignored
            if (robot == robotOfMarker_.end() || (only && robot->second != *only) ||
                seen[robot->second])
                continue;
            std::array<Eigen::Vector2d, 4> c;
            for (std::size_t j = 0; j < 4; ++j)
                c[j] = Eigen::Vector2d(corners[k][j].x + roi.x, corners[k][j].y + roi.y);
            seen[robot->second] = c;
        }
    };
    // Paper, section 3.3: a robot found in the last frame is looked for near its prediction
    // only; the whole frame is searched once if anyone is missing.
    bool anyLost = false;
    for (std::size_t i = 0; i < config_.robots.size(); ++i) {
        const Track& track = tracks_[i];
        if (!track.found || !(arucoSizePx_[i] > 0)) {
            anyLost = true;
            continue;
        }
        const Eigen::Vector2d predicted =
            track.pixel + track.velocity * std::max(0.0, t - track.time);
        // The marker's half diagonal (any rotation) plus 0.3 sides of slack beyond the prediction
        // (about 3 cm for a 9 cm marker: many frames of a robot's motion).
        const double half = arucoSizePx_[i] * (0.71 + 0.3) + 4;
        const cv::Rect roi = cv::Rect(static_cast<int>(std::floor(predicted.x() - half)),
                                      static_cast<int>(std::floor(predicted.y() - half)),
                                      static_cast<int>(std::ceil(2 * half)) + 1,
                                      static_cast<int>(std::ceil(2 * half)) + 1) &
                             frameRect;
        if (roi.width < 16 || roi.height < 16 || !predicted.allFinite()) {
            anyLost = true;
            continue;
        }
        detect(roi, i);
        ++localSearches_;
        if (!seen[i]) anyLost = true;
    }
    if (anyLost) {
        detect(frameRect, std::nullopt);
        ++wholeFrameSearches_;
    }

    std::vector<RobotObservation> out;
    out.reserve(config_.robots.size());
    for (std::size_t i = 0; i < config_.robots.size(); ++i) {
        Track& track = tracks_[i];
        RobotObservation obs;
        obs.id = config_.robots[i].id;
        obs.name = config_.robots[i].name;
        std::optional<std::array<Eigen::Vector2d, 4>> floor;
        if (seen[i]) {
            const auto g =
                h_.toGround(std::vector<Eigen::Vector2d>(seen[i]->begin(), seen[i]->end()));
            if (g[0] && g[1] && g[2] && g[3]) floor = std::array{*g[0], *g[1], *g[2], *g[3]};
        }
        if (!floor) {
            track = Track{};
            out.push_back(std::move(obs));
            continue;
        }
        const auto& c = *seen[i];
        const auto& f = *floor;
        // On the floor the marker is a square: its centre is the mean of its corners there (not
        // in the image, where perspective moves the centre), and the heading runs from the
        // midpoint of the left edge (corners 0, 3) to that of the right edge (corners 1, 2).
        const Eigen::Vector2d centre = (f[0] + f[1] + f[2] + f[3]) / 4;
        const Eigen::Vector2d dir = (f[1] + f[2]) / 2 - (f[0] + f[3]) / 2;
        obs.found = true;
        obs.pose = {centre.x(), centre.y(), std::atan2(dir.y(), dir.x())};
        obs.imageBody = (c[0] + c[1] + c[2] + c[3]) / 4;
        obs.imageFront = (c[1] + c[2]) / 2;
        const double dt = t - track.time;
        track.velocity = track.found && dt > 0 ? Eigen::Vector2d((obs.imageBody - track.pixel) / dt)
                                               : Eigen::Vector2d::Zero();
        track.pixel = obs.imageBody;
        track.time = t;
        track.found = true;
        arucoSizePx_[i] = std::max((c[1] - c[0]).norm(), (c[3] - c[0]).norm());
        out.push_back(std::move(obs));
    }
    return out;
}

cv::Mat MarkerTracker::mask(const cv::Mat& hsv, const ColourBand& band) const {
    const double sMin = std::round(options_.minSaturation * 255),
                 vMin = std::round(options_.minValue * 255);
    cv::Mat out;
    if (band.hueLo <= band.hueHi) {
        cv::inRange(hsv, cv::Scalar(band.hueLo, sMin, vMin), cv::Scalar(band.hueHi, 255, 255), out);
    } else {
        cv::Mat upper;
        cv::inRange(hsv, cv::Scalar(band.hueLo, sMin, vMin), cv::Scalar(179, 255, 255), out);
        cv::inRange(hsv, cv::Scalar(0, sMin, vMin), cv::Scalar(band.hueHi, 255, 255), upper);
        out |= upper;
    }
    return out;
}

double MarkerTracker::groundAreaPerPixel(const Eigen::Vector2d& p) const {
    const auto g0 = h_.toGround(p), gu = h_.toGround(p + Eigen::Vector2d(1, 0)),
               gv = h_.toGround(p + Eigen::Vector2d(0, 1));
    if (!g0 || !gu || !gv) return 0;
    const Eigen::Vector2d a = *gu - *g0, b = *gv - *g0;
    return std::abs(a.x() * b.y() - a.y() * b.x());
}

std::optional<MarkerTracker::Detection>
MarkerTracker::detect(const cv::Mat& hsv, const cv::Point& offset, const cv::Size& frame,
                      std::size_t robot, const std::optional<Eigen::Vector2d>& near) const {
    const MarkerGeometry& geometry = config_.marker;
    const double bodyArea = M_PI * geometry.bodyDiameter * geometry.bodyDiameter / 4;
    const double frontArea = M_PI * geometry.frontDiameter * geometry.frontDiameter / 4;
    const double bodyOnlyFraction = 1 - frontArea / bodyArea;

    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(mask(hsv, bodyBands_[robot]), labels, stats,
                                                   centroids, 8, CV_32S);
    struct Candidate {
        int label;
        int area;
        Eigen::Vector2d centroid; // frame pixels
        double expectedArea;      // pixels, whole disc
        double rank;
    };
    std::vector<Candidate> candidates;
    for (int l = 1; l < n; ++l) {
        const int area = stats.at<int>(l, cv::CC_STAT_AREA);
        if (area < kSpeckleArea) continue;
        const int x = stats.at<int>(l, cv::CC_STAT_LEFT) + offset.x,
                  y = stats.at<int>(l, cv::CC_STAT_TOP) + offset.y;
        const int w = stats.at<int>(l, cv::CC_STAT_WIDTH), h = stats.at<int>(l, cv::CC_STAT_HEIGHT);
        // A marker cut by the image border would give a biased centre: such a robot is not seen.
        if (x <= 0 || y <= 0 || x + w >= frame.width || y + h >= frame.height) continue;
        const Eigen::Vector2d c(centroids.at<double>(l, 0) + offset.x,
                                centroids.at<double>(l, 1) + offset.y);
        const double perPixel = groundAreaPerPixel(c);
        if (!(perPixel > 0)) continue;
        const double expected = bodyArea / perPixel;
        if (area < (options_.minAreaFraction - (1 - bodyOnlyFraction)) * expected ||
            area > options_.maxAreaFraction * expected)
            continue;
        const double rank = near ? (c - *near).squaredNorm() : -double(area);
        candidates.push_back({l, area, c, expected, rank});
    }
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& a, const Candidate& b) { return a.rank < b.rank; });

    for (const Candidate& cand : candidates) {
        const double radius = std::sqrt(cand.expectedArea / M_PI);
        const double expectedFront = cand.expectedArea * frontArea / bodyArea;
        const cv::Rect box(stats.at<int>(cand.label, cv::CC_STAT_LEFT) - 2,
                           stats.at<int>(cand.label, cv::CC_STAT_TOP) - 2,
                           stats.at<int>(cand.label, cv::CC_STAT_WIDTH) + 4,
                           stats.at<int>(cand.label, cv::CC_STAT_HEIGHT) + 4);
        const cv::Rect window = box & cv::Rect(0, 0, hsv.cols, hsv.rows);
        cv::Mat fLabels, fStats, fCentroids;
        const int fn = cv::connectedComponentsWithStats(mask(hsv(window), frontBands_[robot]),
                                                        fLabels, fStats, fCentroids, 8, CV_32S);
        // The front dot is the one nearest the body's centre and inside the disc: another robot's
        // dot is at least a body diameter minus the offset away, so it never wins when robots
        // touch.
        int best = -1;
        double bestDistance = radius;
        Eigen::Vector2d bestCentroid;
        for (int l = 1; l < fn; ++l) {
            const int area = fStats.at<int>(l, cv::CC_STAT_AREA);
            if (area < kFrontMinArea * expectedFront || area > kFrontMaxArea * expectedFront)
                continue;
            const Eigen::Vector2d c(fCentroids.at<double>(l, 0) + window.x + offset.x,
                                    fCentroids.at<double>(l, 1) + window.y + offset.y);
            const double d = (c - cand.centroid).norm();
            if (d < bestDistance) {
                bestDistance = d;
                best = l;
                bestCentroid = c;
            }
        }
        if (best < 0) continue;
        const int fArea = fStats.at<int>(best, cv::CC_STAT_AREA);
        const double total = cand.area + fArea;
        if (total < options_.minAreaFraction * cand.expectedArea ||
            total > options_.maxAreaFraction * cand.expectedArea)
            continue;
        // The whole disc's centroid: the body ring's pixels plus the front dot's, which fill its
        // hole.
        const Eigen::Vector2d body = (cand.centroid * cand.area + bestCentroid * fArea) / total;
        return Detection{body, bestCentroid, cand.rank};
    }
    return std::nullopt;
}

std::vector<cv::Rect> MarkerTracker::colourfulRegions(const cv::Mat& hsv) const {
    // Every marker is saturated and bright whatever its hue: one mask and one labelling of the
    // whole frame find all places where any marker can be, and each lost robot is then looked for
    // only there (one full-frame pass instead of one per lost robot).
    cv::Mat colourful;
    cv::inRange(hsv,
                cv::Scalar(0, std::round(options_.minSaturation * 255),
                           std::round(options_.minValue * 255)),
                cv::Scalar(180, 255, 255), colourful);
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(colourful, labels, stats, centroids, 8, CV_32S);
    const MarkerGeometry& geometry = config_.marker;
    const double bodyArea = M_PI * geometry.bodyDiameter * geometry.bodyDiameter / 4;
    std::vector<cv::Rect> out;
    for (int l = 1; l < n; ++l) {
        const int area = stats.at<int>(l, cv::CC_STAT_AREA);
        if (area < kSpeckleArea) continue;
        const double perPixel =
            groundAreaPerPixel({centroids.at<double>(l, 0), centroids.at<double>(l, 1)});
        // Only a lower bound: touching robots make one region.
        if (!(perPixel > 0) || area < options_.minAreaFraction * bodyArea / perPixel) continue;
        const cv::Rect box(
            stats.at<int>(l, cv::CC_STAT_LEFT) - 2, stats.at<int>(l, cv::CC_STAT_TOP) - 2,
            stats.at<int>(l, cv::CC_STAT_WIDTH) + 4, stats.at<int>(l, cv::CC_STAT_HEIGHT) + 4);
        out.push_back(box & cv::Rect(0, 0, hsv.cols, hsv.rows));
    }
    return out;
}

std::optional<MarkerTracker::Detection>
MarkerTracker::searchWholeFrame(const cv::Mat& hsv, const std::vector<cv::Rect>& regions,
                                std::size_t robot,
                                const std::optional<Eigen::Vector2d>& near) const {
    std::optional<Detection> best;
    for (const cv::Rect& r : regions) {
        auto d = detect(hsv(r), r.tl(), hsv.size(), robot, near);
        if (d && (!best || d->rank < best->rank)) best = d;
    }
    return best;
}

std::vector<RobotObservation> MarkerTracker::track(const cv::Mat& bgr, double t) {
    if (bgr.empty() || bgr.type() != CV_8UC3)
        throw std::invalid_argument("tracker: frames must be 8-bit BGR");
    if (config_.usesAruco()) return trackAruco(bgr, t);
    const cv::Rect frameRect(0, 0, bgr.cols, bgr.rows);
    const MarkerGeometry& geometry = config_.marker;
    const double bodyArea = M_PI * geometry.bodyDiameter * geometry.bodyDiameter / 4;
    cv::Mat fullHsv; // converted once per frame, only if someone needs the whole-frame search
    std::vector<cv::Rect> regions;
    std::vector<RobotObservation> out;
    out.reserve(config_.robots.size());
    for (std::size_t i = 0; i < config_.robots.size(); ++i) {
        Track& track = tracks_[i];
        std::optional<Detection> d;
        std::optional<Eigen::Vector2d> predicted;
        if (track.found) {
            // Paper, section 3.3: "image processing is done locally in a small neighborhood".
            predicted = track.pixel + track.velocity * std::max(0.0, t - track.time);
            const double perPixel = groundAreaPerPixel(*predicted);
            if (perPixel > 0 && predicted->allFinite()) {
                const double radius = std::sqrt(bodyArea / perPixel / M_PI);
                const double half = radius * (1 + 2 * options_.searchRadiusBodies);
                const cv::Rect roi = cv::Rect(static_cast<int>(std::floor(predicted->x() - half)),
                                              static_cast<int>(std::floor(predicted->y() - half)),
                                              static_cast<int>(std::ceil(2 * half)) + 1,
                                              static_cast<int>(std::ceil(2 * half)) + 1) &
                                     frameRect;
                if (roi.area() > 0) {
                    cv::Mat hsv;
                    cv::cvtColor(bgr(roi), hsv, cv::COLOR_BGR2HSV);
                    d = detect(hsv, roi.tl(), bgr.size(), i, predicted);
                    ++localSearches_;
                }
            }
        }
        const bool foundLocally = d.has_value();
        if (!d) {
            if (fullHsv.empty()) {
                cv::cvtColor(bgr, fullHsv, cv::COLOR_BGR2HSV);
                regions = colourfulRegions(fullHsv);
            }
            d = searchWholeFrame(fullHsv, regions, i, predicted);
            ++wholeFrameSearches_;
        }

        RobotObservation obs;
        obs.id = config_.robots[i].id;
        obs.name = config_.robots[i].name;
        std::optional<Eigen::Vector2d> groundBody, groundFront;
        if (d) {
            groundBody = h_.toGround(d->body);
            groundFront = h_.toGround(d->front);
        }
        if (groundBody && groundFront) {
            obs.found = true;
            obs.imageBody = d->body;
            obs.imageFront = d->front;
            // Heading on the floor, never in pixels: perspective skews image angles.
            const Eigen::Vector2d dir = *groundFront - *groundBody;
            obs.pose = {groundBody->x(), groundBody->y(), std::atan2(dir.y(), dir.x())};
            const double dt = t - track.time;
            // A robot found again by the whole-frame search jumped (or was lost): its velocity
            // would extrapolate the jump, so the prediction starts from rest.
            track.velocity = foundLocally && dt > 0 ? Eigen::Vector2d((d->body - track.pixel) / dt)
                                                    : Eigen::Vector2d::Zero();
            track.pixel = d->body;
            track.time = t;
            track.found = true;
        } else {
            track = Track{};
        }
        out.push_back(std::move(obs));
    }
    return out;
}

} // namespace coopdyna
