// Tracking on simulated-camera frames with known poses: accuracy under noise and lighting change,
// identities when robots pass close, a robot leaving the view, the local search and its fallback.
#include "files/MazeFile.h"
#include "vision/MarkerTracker.h"
#include "vision/RobotMarkerConfig.h"
#include "vision/SimulatedCamera.h"

#include <cmath>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace coopdyna {
namespace {

Maze paperMaze() {
    const MazeLoad load =
        loadMazeFile(QString(COOPDYNA_RESOURCE_DIR) + "/mazes/paper-two-robots.maze");
    return load.maze ? *load.maze : Maze(6, 8, 0.25);
}

SimulatedCameraOptions noisyOptions() {
    SimulatedCameraOptions o;
    o.noiseSigma = 6;
    o.lightingAmplitude = 0.2;
    o.lightingPeriodS = 4; // fast enough that one test sees the full +-20 % swing
    o.gradientAmplitude = 0.15;
    o.seed = 7;
    return o;
}

double headingError(double a, double b) {
    return std::abs(wrapAngle(a - b));
}

TEST(RobotMarkerConfig, TheShippedRobotsJsonIsTheDefault) {
    const RobotConfigLoad load =
        loadRobotMarkerConfig(QString(COOPDYNA_RESOURCE_DIR) + "/robots.json");
    ASSERT_TRUE(load.config) << load.error;
    const RobotMarkerConfig d = defaultRobotMarkerConfig();
    ASSERT_EQ(load.config->robots.size(), 2u);
    EXPECT_EQ(load.config->robots[0].name, "blue");
    EXPECT_EQ(load.config->robots[1].bodyRgb, (Rgb{210, 40, 40}));
    EXPECT_EQ(load.config->robots[1].frontRgb, d.robots[1].frontRgb);
    EXPECT_DOUBLE_EQ(load.config->marker.frontOffset, 0.03);
    // Round trip through the writer.
    const RobotConfigLoad again =
        robotMarkerConfigFromJson(robotMarkerConfigToJson(*load.config), "again");
    ASSERT_TRUE(again.config) << again.error;
    EXPECT_EQ(again.config->robots[0].bodyRgb, load.config->robots[0].bodyRgb);
}

TEST(RobotMarkerConfig, RefusesBadConfigurationsNamingTheProblem) {
    const auto error =
        [](const std::string& robots,
           const std::string& marker =
               R"({"body_diameter_m":0.1,"front_diameter_m":0.035,"front_offset_m":0.03})") {
            return robotMarkerConfigFromJson(QByteArray::fromStdString(R"({"marker":)" + marker +
                                                                       R"(,"robots":)" + robots +
                                                                       "}"),
                                             "r.json")
                .error;
        };
    const std::string blue =
        R"({"id":1,"name":"blue","body_rgb":[40,80,220],"front_rgb":[240,220,30]})";
    EXPECT_EQ(error("[" + blue + "]"), "");
    EXPECT_EQ(error("[" + blue + "," + blue + "]"), "r.json: robots[1]: duplicate id 1");
    EXPECT_EQ(error(R"([{"id":1,"name":"blue","body_rgb":[40,80],"front_rgb":[240,220,30]}])"),
              "r.json: robots[0].body_rgb must be [r, g, b]");
    EXPECT_EQ(
        error(R"([{"id":1,"name":"grey","body_rgb":[120,120,130],"front_rgb":[240,220,30]}])"),
        "r.json: robots[0].body_rgb [120, 120, 130] is too grey or dark to segment by colour");
    EXPECT_EQ(error("[" + blue + "]",
                    R"({"body_diameter_m":0.1,"front_diameter_m":0.05,"front_offset_m":0.04})"),
              "r.json: marker: the front dot (offset + diameter/2) must lie inside the body disc");
    EXPECT_EQ(error("[" + blue + "]",
                    R"({"body_diameter_m":"big","front_diameter_m":0.05,"front_offset_m":0.04})"),
              "r.json: marker.body_diameter_m must be a number (metres)");
}

TEST(MarkerTracker, RefusesColoursItCannotTellApart) {
    RobotMarkerConfig c = defaultRobotMarkerConfig();
    c.robots[1].bodyRgb = {60, 70, 225}; // another blue
    EXPECT_THROW(MarkerTracker(c, PlaneHomography()), std::invalid_argument);
    c.robots[1].bodyRgb = {230, 200, 30}; // the front dot's yellow
    EXPECT_THROW(MarkerTracker(c, PlaneHomography()), std::invalid_argument);
}

TEST(MarkerTracker, TracksKnownPosesUnderNoiseAndLightingChange) {
    const SimulatedCamera camera(paperMaze(), defaultRobotMarkerConfig(), noisyOptions());
    MarkerTracker tracker(camera.markers(), camera.homography());
    double sumPos = 0, sumHeading = 0, worstPos = 0;
    int samples = 0;
    double minGain = 2, maxGain = 0;
    const int frames = 120;
    for (int k = 0; k < frames; ++k) {
        const double t = k / 30.0;
        // Blue drives a circle, red a line below it while spinning (their discs never overlap).
        const std::vector<GroundPose> truth{
            {1.0 + 0.5 * std::cos(t), 0.75 + 0.4 * std::sin(t), wrapAngle(t + M_PI / 2)},
            {0.3 + 0.35 * t, 1.32, wrapAngle(2.5 * t)}};
        minGain = std::min(minGain, camera.lightingGain(t));
        maxGain = std::max(maxGain, camera.lightingGain(t));
        const auto seen = tracker.track(camera.render(truth, t), t);
        ASSERT_EQ(seen.size(), 2u);
        for (std::size_t i = 0; i < 2; ++i) {
            ASSERT_TRUE(seen[i].found) << "robot " << i << " frame " << k;
            const double e = std::hypot(seen[i].pose.x - truth[i].x, seen[i].pose.y - truth[i].y);
            worstPos = std::max(worstPos, e);
            sumPos += e * e;
            const double h = headingError(seen[i].pose.heading, truth[i].heading);
            sumHeading += h * h;
            ++samples;
        }
        EXPECT_EQ(seen[0].id, 1);
        EXPECT_EQ(seen[1].name, "red");
    }
    EXPECT_LT(minGain, 0.82); // the test really covered the brightness swing
    EXPECT_GT(maxGain, 1.18);
    EXPECT_LT(std::sqrt(sumPos / samples), 0.003);
    EXPECT_LT(worstPos, 0.008);
    EXPECT_LT(std::sqrt(sumHeading / samples), 2.0 * M_PI / 180);
    // After the first frame the robots are followed locally.
    EXPECT_EQ(tracker.wholeFrameSearches(), 2);
    EXPECT_EQ(tracker.localSearches(), 2 * (frames - 1));
}

TEST(MarkerTracker, KeepsIdentitiesWhenRobotsPassClose) {
    const SimulatedCamera camera(paperMaze(), defaultRobotMarkerConfig(), noisyOptions());
    MarkerTracker tracker(camera.markers(), camera.homography());
    double closest = 1e9;
    for (int k = 0; k <= 60; ++k) {
        const double t = k / 30.0;
        // Head-on, offset sideways by 0.105 m: the discs (0.10 m) almost touch, each front dot
        // pointing at the other robot, as the robots swap sides.
        const double s = -0.4 + 0.8 * k / 60.0;
        const std::vector<GroundPose> truth{{1.0 + s, 0.7, 0.0}, {1.0 - s, 0.805, M_PI}};
        closest = std::min(closest, std::hypot(truth[0].x - truth[1].x, truth[0].y - truth[1].y));
        const auto seen = tracker.track(camera.render(truth, t), t);
        for (std::size_t i = 0; i < 2; ++i) {
            ASSERT_TRUE(seen[i].found) << "robot " << i << " frame " << k;
            EXPECT_LT(std::hypot(seen[i].pose.x - truth[i].x, seen[i].pose.y - truth[i].y), 0.008)
                << "robot " << i << " frame " << k;
            EXPECT_LT(headingError(seen[i].pose.heading, truth[i].heading), 5 * M_PI / 180)
                << "robot " << i << " frame " << k;
        }
    }
    EXPECT_LT(closest, 0.106);
}

TEST(MarkerTracker, ReportsARobotThatLeavesTheViewAsLostAndFindsItAgain) {
    const SimulatedCamera camera(paperMaze(), defaultRobotMarkerConfig(), noisyOptions());
    MarkerTracker tracker(camera.markers(), camera.homography());
    // Red drives off the left edge of the arena and out of the image, then reappears elsewhere.
    const auto redAt = [](int k) -> GroundPose {
        if (k < 40) return {0.5 - 0.05 * k, 0.6, M_PI};
        return {1.6, 1.1, 0.5};
    };
    bool sawLost = false;
    for (int k = 0; k < 45; ++k) {
        const double t = k / 30.0;
        const GroundPose red = redAt(k);
        const std::vector<GroundPose> truth{{1.0, 0.4, 0.0}, red};
        const auto seen = tracker.track(camera.render(truth, t), t);
        EXPECT_TRUE(seen[0].found) << "blue stays in view, frame " << k;
        const auto pixel = camera.homography().toImage({red.x, red.y});
        const double radiusPx = 30; // generous: the whole disc and some noise
        const bool wellInside =
            pixel->x() > radiusPx && pixel->x() < camera.options().width - radiusPx;
        const bool gone = pixel->x() < -radiusPx;
        if (wellInside) {
            EXPECT_TRUE(seen[1].found) << "frame " << k;
            if (seen[1].found) {
                EXPECT_LT(std::hypot(seen[1].pose.x - red.x, seen[1].pose.y - red.y), 0.01);
            }
        }
        if (gone) {
            EXPECT_FALSE(seen[1].found) << "frame " << k;
            sawLost = true;
        }
    }
    EXPECT_TRUE(sawLost);
}

TEST(MarkerTracker, FallsBackToTheWholeFrameWhenTheRobotJumps) {
    const SimulatedCamera camera(paperMaze(), defaultRobotMarkerConfig(), noisyOptions());
    MarkerTracker tracker(camera.markers(), camera.homography());
    std::vector<GroundPose> truth{{0.5, 0.5, 0.0}, {1.5, 1.0, 1.0}};
    ASSERT_TRUE(tracker.track(camera.render(truth, 0), 0)[0].found);
    truth[0] = {1.7, 0.3, -1.0}; // far outside the neighbourhood: a kidnapped robot
    const long long before = tracker.wholeFrameSearches();
    const auto seen = tracker.track(camera.render(truth, 1 / 30.0), 1 / 30.0);
    ASSERT_TRUE(seen[0].found);
    EXPECT_LT(std::hypot(seen[0].pose.x - 1.7, seen[0].pose.y - 0.3), 0.008);
    EXPECT_EQ(tracker.wholeFrameSearches(), before + 1);
}

TEST(MarkerTracker, MeasuresHeadingOnTheFloorUnderStrongPerspectiveAndARotatedCamera) {
    const Maze maze = paperMaze();
    // The camera looks at the arena upside down (row 0 at the bottom of the image) and steeply:
    // the near edge is twice as wide as the far one, so image angles differ from floor angles.
    const std::vector<cv::Point2f> ground{{0, 0}, {2.0f, 0}, {2.0f, 1.5f}, {0, 1.5f}};
    const std::vector<cv::Point2f> image{{1100, 680}, {180, 680}, {420, 120}, {860, 120}};
    const cv::Mat m = cv::getPerspectiveTransform(ground, image);
    SimulatedCameraOptions o = noisyOptions();
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            o.groundToImage(r, c) = m.at<double>(r, c);
    const SimulatedCamera camera(maze, defaultRobotMarkerConfig(), o);
    MarkerTracker tracker(camera.markers(), camera.homography());
    double sumHeading = 0, worstPixelAngle = 0;
    int n = 0;
    for (int k = 0; k < 24; ++k) {
        const double t = k / 30.0;
        const double heading = wrapAngle(k * M_PI / 12);
        const std::vector<GroundPose> truth{{0.6, 0.5, heading},
                                            {1.4, 1.1, wrapAngle(heading + 1)}};
        const auto seen = tracker.track(camera.render(truth, t), t);
        for (std::size_t i = 0; i < 2; ++i) {
            ASSERT_TRUE(seen[i].found) << "robot " << i << " frame " << k;
            const double e = headingError(seen[i].pose.heading, truth[i].heading);
            sumHeading += e * e;
            ++n;
            EXPECT_LT(std::hypot(seen[i].pose.x - truth[i].x, seen[i].pose.y - truth[i].y), 0.006);
            // How wrong a heading measured in pixels would be (rotation removed): the test only
            // means something if that error is large.
            const Eigen::Vector2d d = seen[i].imageFront - seen[i].imageBody;
            worstPixelAngle = std::max(
                worstPixelAngle, headingError(std::atan2(d.y(), d.x()) + M_PI, truth[i].heading));
        }
    }
    EXPECT_LT(std::sqrt(sumHeading / n), 2.0 * M_PI / 180);
    EXPECT_GT(worstPixelAngle, 5.0 * M_PI / 180);
}

TEST(SimulatedCamera, IsDeterministicAndSeedDependent) {
    const SimulatedCamera a(paperMaze(), defaultRobotMarkerConfig(), noisyOptions());
    const SimulatedCamera b(paperMaze(), defaultRobotMarkerConfig(), noisyOptions());
    SimulatedCameraOptions other = noisyOptions();
    other.seed = 8;
    const SimulatedCamera c(paperMaze(), defaultRobotMarkerConfig(), other);
    const std::vector<GroundPose> poses{{1, 1, 0}};
    const cv::Mat fa = a.render(poses, 0.5), fb = b.render(poses, 0.5), fc = c.render(poses, 0.5);
    EXPECT_EQ(cv::norm(fa, fb, cv::NORM_INF), 0.0);
    EXPECT_GT(cv::norm(fa, fc, cv::NORM_INF), 0.0);
    ASSERT_EQ(fa.size(), cv::Size(1280, 720));
    // An obstacle cell renders dark, the floor bright: cell (0,3) is '#' in the paper maze.
    const auto centre = [&](int row, int col) {
        const auto p = a.homography().toImage({(col + 0.5) * 0.25, (row + 0.5) * 0.25});
        return fa.at<cv::Vec3b>(cv::Point(int(p->x()), int(p->y())));
    };
    EXPECT_LT(centre(0, 3)[1], 80);
    EXPECT_GT(centre(0, 4)[1], 120);
}

} // namespace
} // namespace coopdyna
