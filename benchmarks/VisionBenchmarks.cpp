// Accuracy and speed of the colour-marker and ArUco trackers on simulated 1280x720 frames, and the
// lens calibration through a simulated wide-angle lens (docs/performance-vision.md).
#include "grid/Maze.h"
#include "random/Random.h"
#include "vision/HomographyCalibration.h"
#include "vision/LensCalibration.h"
#include "vision/MarkerTracker.h"
#include "vision/SimulatedCamera.h"

#include <benchmark/benchmark.h>
#include <cmath>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

using namespace coopdyna;

namespace {

// The dyna maze's 6x9 grid of 0.25 m cells: 2.25 x 1.5 m of floor in the image.
Maze arena() {
    Maze m(6, 9, 0.25);
    for (const Cell c :
         {Cell{1, 2}, Cell{2, 2}, Cell{3, 2}, Cell{4, 5}, Cell{0, 7}, Cell{1, 7}, Cell{2, 7}})
        m.setObstacle(c, true);
    return m;
}

// A strongly tilted camera (the far edge 30 % narrower), sensor noise and the full +-20 % light
// swing.
SimulatedCameraOptions hardConditions(std::uint64_t seed) {
    SimulatedCameraOptions o;
    o.noiseSigma = 6;
    o.lightingAmplitude = 0.2;
    o.lightingPeriodS = 10;
    o.gradientAmplitude = 0.15;
    o.seed = seed;
    o.groundToImage = overheadGroundToImage(arena(), o.width, o.height, 0.3);
    return o;
}

Rgb rgbFromHue(double hueDeg, double s, double v) {
    cv::Mat3f hsv(
        1, 1, cv::Vec3f(static_cast<float>(hueDeg), static_cast<float>(s), static_cast<float>(v)));
    cv::Mat3f rgb;
    cv::cvtColor(hsv, rgb, cv::COLOR_HSV2RGB);
    const cv::Vec3f c = rgb(0, 0);
    return {int(std::lround(c[0] * 255)), int(std::lround(c[1] * 255)),
            int(std::lround(c[2] * 255))};
}

// 16 robots: body hues 20 degrees apart, all away from the common yellow front dot.
RobotMarkerConfig sixteenRobots() {
    RobotMarkerConfig c;
    for (int i = 0; i < 16; ++i)
        c.robots.push_back({i + 1,
                            "r" + std::to_string(i + 1),
                            rgbFromHue(std::fmod(78.0 + 20.0 * i, 360.0), 0.85, 0.85),
                            {240, 220, 30}});
    return c;
}

// Robot i of n drives its own circle; smooth, like the rig's cell-to-cell moves.
GroundPose circlePose(int i, int n, double t) {
    const int cols = n > 4 ? 4 : n;
    const double cx = 0.3 + 0.55 * (i % cols), cy = 0.3 + 0.3 * (i / cols);
    const double a = 0.8 * t + i;
    const double r = n > 4 ? 0.06 : 0.3;
    return {cx + r * std::cos(a), cy + r * std::sin(a), wrapAngle(a + M_PI / 2)};
}

void runAccuracy(benchmark::State& state, const RobotMarkerConfig& robots, TrackerOptions options) {
    cv::setNumThreads(1);
    const SimulatedCamera camera(arena(), robots, hardConditions(11));
    MarkerTracker tracker(robots, camera.homography(), options);
    const int n = static_cast<int>(robots.robots.size());
    double sumPos = 0, sumHeading = 0;
    long long found = 0, total = 0, frame = 0;
    for (auto _ : state) {
        state.PauseTiming();
        const double t = static_cast<double>(frame++) / 30.0;
        std::vector<GroundPose> truth;
        for (int i = 0; i < n; ++i)
            truth.push_back(circlePose(i, n, t));
        const cv::Mat image = camera.render(truth, t);
        state.ResumeTiming();
        const auto seen = tracker.track(image, t);
        state.PauseTiming();
        for (int i = 0; i < n; ++i) {
            ++total;
            if (!seen[i].found) continue;
            ++found;
            const double e = std::hypot(seen[i].pose.x - truth[i].x, seen[i].pose.y - truth[i].y);
            const double h = wrapAngle(seen[i].pose.heading - truth[i].heading);
            sumPos += e * e;
            sumHeading += h * h;
        }
        state.ResumeTiming();
    }
    state.counters["pos_rms_mm"] = found ? 1000 * std::sqrt(sumPos / found) : -1;
    state.counters["heading_rms_deg"] = found ? 180 / M_PI * std::sqrt(sumHeading / found) : -1;
    state.counters["found_pct"] = total ? 100.0 * found / total : 0;
}

} // namespace

// Accuracy target: position RMS <= 5 mm, heading RMS <= 2 deg, found in >= 99 % (the default two
// robots).
static void BM_TrackAccuracyTwoRobots(benchmark::State& state) {
    runAccuracy(state, defaultRobotMarkerConfig(), {});
}
BENCHMARK(BM_TrackAccuracyTwoRobots)->Iterations(600)->Unit(benchmark::kMillisecond);

static void BM_TrackAccuracySixteenRobots(benchmark::State& state) {
    TrackerOptions narrow;
    narrow.hueToleranceDeg = 8; // 16 identities need narrower colour classes
    runAccuracy(state, sixteenRobots(), narrow);
}
BENCHMARK(BM_TrackAccuracySixteenRobots)->Iterations(300)->Unit(benchmark::kMillisecond);

// Speed target: 16 robots in a 1280x720 frame in <= 5 ms on one core once they are found.
static void BM_TrackSixteenRobotsOnceFound(benchmark::State& state) {
    cv::setNumThreads(1);
    const RobotMarkerConfig robots = sixteenRobots();
    const SimulatedCamera camera(arena(), robots, hardConditions(12));
    TrackerOptions narrow;
    narrow.hueToleranceDeg = 8;
    MarkerTracker tracker(robots, camera.homography(), narrow);
    // A short clip, rendered beforehand; playing it back and forth keeps the motion smooth.
    const int clip = 16;
    std::vector<cv::Mat> frames;
    for (int k = 0; k < clip; ++k) {
        std::vector<GroundPose> poses;
        for (int i = 0; i < 16; ++i)
            poses.push_back(circlePose(i, 16, k / 30.0));
        frames.push_back(camera.render(poses, k / 30.0));
    }
    for (const auto& o : tracker.track(frames[0], 0))
        if (!o.found) state.SkipWithError("a robot was not found in the first frame");
    const long long wholeBefore = tracker.wholeFrameSearches();
    long long k = 0, found = 0;
    for (auto _ : state) {
        const long long step = k % (2 * clip - 2);
        const long long index = step < clip ? step : 2 * clip - 2 - step;
        const double t = static_cast<double>(k++) / 30.0;
        for (const auto& o : tracker.track(frames[static_cast<std::size_t>(index)], t))
            found += o.found;
    }
    state.counters["found_pct"] =
        100.0 * static_cast<double>(found) / (16.0 * static_cast<double>(k));
    state.counters["whole_frame_searches"] =
        static_cast<double>(tracker.wholeFrameSearches() - wholeBefore);
    state.SetItemsProcessed(state.iterations() * 16);
}
BENCHMARK(BM_TrackSixteenRobotsOnceFound)->Unit(benchmark::kMillisecond);

// For comparison: the first frame, when everyone is searched on the whole image.
static void BM_FindSixteenRobotsWholeFrame(benchmark::State& state) {
    cv::setNumThreads(1);
    const RobotMarkerConfig robots = sixteenRobots();
    const SimulatedCamera camera(arena(), robots, hardConditions(13));
    TrackerOptions narrow;
    narrow.hueToleranceDeg = 8;
    MarkerTracker tracker(robots, camera.homography(), narrow);
    std::vector<GroundPose> poses;
    for (int i = 0; i < 16; ++i)
        poses.push_back(circlePose(i, 16, 0));
    const cv::Mat frame = camera.render(poses, 0);
    for (auto _ : state) {
        tracker.reset();
        benchmark::DoNotOptimize(tracker.track(frame, 0));
    }
}
BENCHMARK(BM_FindSixteenRobotsWholeFrame)->Unit(benchmark::kMillisecond);

// The simulated camera itself: it must keep up with 30 fps on the capture thread.
static void BM_RenderSimulatedFrame(benchmark::State& state) {
    cv::setNumThreads(1);
    const SimulatedCamera camera(arena(), defaultRobotMarkerConfig(), hardConditions(14));
    double t = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(camera.render({circlePose(0, 2, t), circlePose(1, 2, t)}, t));
        t += 1 / 30.0;
    }
}
BENCHMARK(BM_RenderSimulatedFrame)->Unit(benchmark::kMillisecond);

namespace {

// ---- Lens and ArUco (issue 16) ----

constexpr double kLensK1 = -0.2; // a typical webcam's barrel distortion

SimulatedCameraOptions lensConditions(std::uint64_t seed, double k1) {
    SimulatedCameraOptions o = hardConditions(seed);
    o.lensK1 = k1;
    return o;
}

RobotMarkerConfig sixteenArucoRobots() {
    RobotMarkerConfig c;
    c.marker.arucoDictionary = "DICT_4X4_50";
    c.marker.arucoSide = 0.09;
    for (int i = 0; i < 16; ++i)
        c.robots.push_back({i + 1, "a" + std::to_string(i + 1), {}, {}, i});
    return c;
}

// The operator's lens calibration: 14 chessboard views (9x6 inner corners, 4 cm squares) held in
// front of the camera, as many as are found fitted by calibrateLens.
LensCalibration calibrateSimulatedLens(const SimulatedCamera& camera, int* views = nullptr) {
    const ChessboardSpec board{9, 6, 0.04};
    const double f = camera.lens() ? camera.lens()->fx() : 0.72 * camera.options().width;
    std::vector<std::vector<cv::Point2f>> found;
    const auto poses =
        chessboardCalibrationPoses(board, camera.options().width, camera.options().height, f, 14);
    for (std::size_t i = 0; i < poses.size(); ++i)
        if (auto c = findChessboard(
                camera.renderChessboard(board, poses[i].first, poses[i].second, 0.7 * double(i)),
                board))
            found.push_back(*c);
    if (views) *views = static_cast<int>(found.size());
    return calibrateLens(found, board, cv::Size(camera.options().width, camera.options().height));
}

// The operator's ground calibration: nine points clicked (the outer corners, the middle of each
// edge, the centre), each 0.3 px off in a seeded direction; with `lens`, undistorted first.
Calibration clickedCalibration(const SimulatedCamera& camera,
                               const std::optional<CameraIntrinsics>& lens) {
    const Maze& m = camera.maze();
    const double w = m.cols() * m.cellSide(), h = m.rows() * m.cellSide();
    std::vector<PointPair> pairs;
    Random rng(99);
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
            const Eigen::Vector2d g(w * i / 2, h * j / 2);
            const double a = 2 * M_PI * rng.uniform();
            pairs.push_back(
                {*camera.groundMap().toImage(g) + 0.3 * Eigen::Vector2d(std::cos(a), std::sin(a)),
                 g});
        }
    return fitCalibration(pairs, {}, camera.options().width, camera.options().height, lens);
}

// Sixteen robots on a 4 x 4 lattice that drifts across the whole arena (wrapping at its edges), so
// that over the frames every robot visits the corner cells too; each turns as it goes.
std::vector<GroundPose> latticePoses(const Maze& m, int frame, double margin) {
    const double w = m.cols() * m.cellSide() - 2 * margin, h = m.rows() * m.cellSide() - 2 * margin;
    std::vector<GroundPose> out;
    for (int i = 0; i < 16; ++i) {
        const double fx = std::fmod((i % 4) / 4.0 + 0.0131 * frame, 1.0);
        const double fy = std::fmod((i / 4) / 4.0 + 0.0173 * frame, 1.0);
        out.push_back({margin + fx * w, margin + fy * h, wrapAngle(0.29 * frame + 0.8 * i)});
    }
    return out;
}

struct Errors {
    long long total = 0, found = 0;
    double sumPos = 0, sumHeading = 0, worst = 0;
    void add(const RobotObservation& o, const GroundPose& truth) {
        ++total;
        if (!o.found) return;
        ++found;
        const double e = std::hypot(o.pose.x - truth.x, o.pose.y - truth.y);
        const double a = wrapAngle(o.pose.heading - truth.heading);
        sumPos += e * e;
        sumHeading += a * a;
        worst = std::max(worst, e);
    }
    void report(benchmark::State& state) const {
        state.counters["found_pct"] = total ? 100.0 * found / total : 0;
        state.counters["pos_rms_mm"] = found ? 1000 * std::sqrt(sumPos / found) : -1;
        state.counters["pos_worst_mm"] = 1000 * worst;
        state.counters["heading_rms_deg"] = found ? 180 / M_PI * std::sqrt(sumHeading / found) : -1;
    }
};

enum LensModel { kCalibratedLens = 0, kHomographyOnly = 1 };

} // namespace

// Lens calibration through k1 = -0.2 (focal length 921.6 px, 1280x720): the recovered fx and k1
// against the truth (targets: fx within 3 %, k1 within 0.04).
static void BM_LensCalibrationRecovery(benchmark::State& state) {
    cv::setNumThreads(1);
    const SimulatedCamera camera(arena(), defaultRobotMarkerConfig(), lensConditions(21, kLensK1));
    LensCalibration fit;
    int views = 0;
    for (auto _ : state)
        fit = calibrateSimulatedLens(camera, &views);
    const CameraIntrinsics& c = fit.intrinsics;
    state.counters["views"] = views;
    state.counters["rms_px"] = c.rmsPx;
    state.counters["fx_err_pct"] = 100 * (c.fx() - camera.lens()->fx()) / camera.lens()->fx();
    state.counters["fy_err_pct"] = 100 * (c.fy() - camera.lens()->fy()) / camera.lens()->fy();
    state.counters["k1"] = c.distCoeffs[0];
    state.counters["k1_err"] = c.distCoeffs[0] - kLensK1;
    state.counters["k2"] = c.distCoeffs[1];
}
BENCHMARK(BM_LensCalibrationRecovery)->Iterations(1)->Unit(benchmark::kMillisecond);

// ArUco robots through the lens over the whole arena, with the lens calibrated from chessboards
// and the ground from nine clicks (arg 0), or the same clicks read by a homography alone (arg 1).
// Targets: found >= 99 %, position RMS <= 5 mm, heading RMS <= 2 deg.
static void BM_ArucoAccuracyThroughLens(benchmark::State& state) {
    cv::setNumThreads(1);
    const RobotMarkerConfig robots = sixteenArucoRobots();
    const SimulatedCamera camera(arena(), robots, lensConditions(22, kLensK1));
    const std::optional<CameraIntrinsics> lens =
        state.range(0) == kCalibratedLens
            ? std::optional<CameraIntrinsics>(calibrateSimulatedLens(camera).intrinsics)
            : std::nullopt;
    const Calibration calibration = clickedCalibration(camera, lens);
    MarkerTracker tracker(robots, calibration.groundMap());
    Errors e;
    int frame = 0;
    for (auto _ : state) {
        state.PauseTiming();
        const auto truth = latticePoses(camera.maze(), frame, 0.07);
        const double t = frame++ / 30.0;
        const cv::Mat image = camera.render(truth, t);
        state.ResumeTiming();
        const auto seen = tracker.track(image, t);
        state.PauseTiming();
        for (std::size_t i = 0; i < seen.size(); ++i)
            e.add(seen[i], truth[i]);
        state.ResumeTiming();
    }
    e.report(state);
    state.counters["click_rms_px"] = calibration.rmsPx;
}
BENCHMARK(BM_ArucoAccuracyThroughLens)
    ->Arg(kCalibratedLens)
    ->Arg(kHomographyOnly)
    ->Iterations(120)
    ->Unit(benchmark::kMillisecond);

// The same ArUco robots without a lens (the camera's exact homography): the tracker's own floor.
static void BM_ArucoAccuracyNoLens(benchmark::State& state) {
    cv::setNumThreads(1);
    const RobotMarkerConfig robots = sixteenArucoRobots();
    const SimulatedCamera camera(arena(), robots, lensConditions(23, 0));
    MarkerTracker tracker(robots, camera.groundMap());
    Errors e;
    int frame = 0;
    for (auto _ : state) {
        state.PauseTiming();
        const auto truth = latticePoses(camera.maze(), frame, 0.07);
        const double t = frame++ / 30.0;
        const cv::Mat image = camera.render(truth, t);
        state.ResumeTiming();
        const auto seen = tracker.track(image, t);
        state.PauseTiming();
        for (std::size_t i = 0; i < seen.size(); ++i)
            e.add(seen[i], truth[i]);
        state.ResumeTiming();
    }
    e.report(state);
}
BENCHMARK(BM_ArucoAccuracyNoLens)->Iterations(120)->Unit(benchmark::kMillisecond);

// Colour markers through the same lens: robot 1 visits every cell centre and the four outer
// corners (7 cm from both edges); robot 2 waits on a grid corner, clear of every spot. Arg as
// for ArUco.
static void BM_ColourAccuracyThroughLens(benchmark::State& state) {
    cv::setNumThreads(1);
    const RobotMarkerConfig robots = defaultRobotMarkerConfig();
    const SimulatedCamera camera(arena(), robots, lensConditions(24, kLensK1));
    const std::optional<CameraIntrinsics> lens =
        state.range(0) == kCalibratedLens
            ? std::optional<CameraIntrinsics>(calibrateSimulatedLens(camera).intrinsics)
            : std::nullopt;
    const Calibration calibration = clickedCalibration(camera, lens);
    MarkerTracker tracker(robots, calibration.groundMap());
    const Maze& m = camera.maze();
    std::vector<Eigen::Vector2d> spots;
    for (int r = 0; r < m.rows(); ++r)
        for (int c = 0; c < m.cols(); ++c)
            spots.emplace_back((c + 0.5) * m.cellSide(), (r + 0.5) * m.cellSide());
    const double w = m.cols() * m.cellSide(), h = m.rows() * m.cellSide();
    for (const auto& corner :
         {Eigen::Vector2d(0.07, 0.07), Eigen::Vector2d(w - 0.07, 0.07),
          Eigen::Vector2d(w - 0.07, h - 0.07), Eigen::Vector2d(0.07, h - 0.07)})
        spots.push_back(corner);
    Errors e;
    int frame = 0;
    double missed = -1;
    for (auto _ : state) {
        state.PauseTiming();
        const Eigen::Vector2d& p = spots[static_cast<std::size_t>(frame) % spots.size()];
        const std::vector<GroundPose> truth{{p.x(), p.y(), wrapAngle(0.4 * frame)},
                                            {1.0 + 0.02 * std::sin(0.1 * frame), 0.75, 0}};
        const double t = frame++ / 30.0;
        const cv::Mat image = camera.render(truth, t);
        state.ResumeTiming();
        const auto seen = tracker.track(image, t);
        state.PauseTiming();
        e.add(seen[0], truth[0]);
        if (!seen[0].found) missed = static_cast<double>((frame - 1) % spots.size());
        state.ResumeTiming();
    }
    e.report(state);
    state.counters["last_missed_spot"] = missed; // -1: none; 54..57 are the corner spots
}
BENCHMARK(BM_ColourAccuracyThroughLens)
    ->Arg(kCalibratedLens)
    ->Arg(kHomographyOnly)
    ->Iterations(116)
    ->Unit(benchmark::kMillisecond);

// Speed target: 16 ArUco robots in a 1280x720 frame in <= 5 ms on one core once they are found
// (local search around each prediction; arg 1: through the lens, with its model).
static void BM_TrackSixteenArucoRobotsOnceFound(benchmark::State& state) {
    cv::setNumThreads(1);
    const RobotMarkerConfig robots = sixteenArucoRobots();
    const SimulatedCamera camera(arena(), robots, lensConditions(25, state.range(0) ? kLensK1 : 0));
    MarkerTracker tracker(robots, camera.groundMap());
    const int clip = 16;
    std::vector<cv::Mat> frames;
    for (int k = 0; k < clip; ++k) {
        std::vector<GroundPose> poses;
        for (int i = 0; i < 16; ++i)
            poses.push_back(circlePose(i, 16, k / 30.0));
        frames.push_back(camera.render(poses, k / 30.0));
    }
    for (const auto& o : tracker.track(frames[0], 0))
        if (!o.found) state.SkipWithError("an ArUco robot was not found in the first frame");
    const long long wholeBefore = tracker.wholeFrameSearches();
    long long k = 0, found = 0;
    for (auto _ : state) {
        const long long step = k % (2 * clip - 2);
        const long long index = step < clip ? step : 2 * clip - 2 - step;
        const double t = static_cast<double>(k++) / 30.0;
        for (const auto& o : tracker.track(frames[static_cast<std::size_t>(index)], t))
            found += o.found;
    }
    state.counters["found_pct"] =
        100.0 * static_cast<double>(found) / (16.0 * static_cast<double>(k));
    state.counters["whole_frame_searches"] =
        static_cast<double>(tracker.wholeFrameSearches() - wholeBefore);
    state.SetItemsProcessed(state.iterations() * 16);
}
BENCHMARK(BM_TrackSixteenArucoRobotsOnceFound)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// For comparison: ArUco detection on the whole frame (the first frame, or anyone lost).
static void BM_FindSixteenArucoRobotsWholeFrame(benchmark::State& state) {
    cv::setNumThreads(1);
    const RobotMarkerConfig robots = sixteenArucoRobots();
    const SimulatedCamera camera(arena(), robots, lensConditions(26, 0));
    MarkerTracker tracker(robots, camera.groundMap());
    std::vector<GroundPose> poses;
    for (int i = 0; i < 16; ++i)
        poses.push_back(circlePose(i, 16, 0));
    const cv::Mat frame = camera.render(poses, 0);
    for (auto _ : state) {
        tracker.reset();
        benchmark::DoNotOptimize(tracker.track(frame, 0));
    }
}
BENCHMARK(BM_FindSixteenArucoRobotsWholeFrame)->Unit(benchmark::kMillisecond);

// The simulated camera with the lens (one remap per frame) and 16 ArUco robots.
static void BM_RenderSimulatedFrameWithLens(benchmark::State& state) {
    cv::setNumThreads(1);
    const RobotMarkerConfig robots = sixteenArucoRobots();
    const SimulatedCamera camera(arena(), robots, lensConditions(27, kLensK1));
    double t = 0;
    for (auto _ : state) {
        std::vector<GroundPose> poses;
        for (int i = 0; i < 16; ++i)
            poses.push_back(circlePose(i, 16, t));
        benchmark::DoNotOptimize(camera.render(poses, t));
        t += 1 / 30.0;
    }
}
BENCHMARK(BM_RenderSimulatedFrameWithLens)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
