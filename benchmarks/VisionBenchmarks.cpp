// Accuracy and speed of the colour-marker tracker on simulated 1280x720 frames
// (docs/performance-vision.md).
#include "grid/Maze.h"
#include "random/Random.h"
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

BENCHMARK_MAIN();
