// ArUco fiducial markers: the robots.json form, the simulated camera drawing them, the tracker
// finding positions and headings over the whole arena (through a wide-angle lens too), unknown IDs.
#include "vision/MarkerTracker.h"
#include "vision/RobotMarkerConfig.h"
#include "vision/SimulatedCamera.h"

#include <cmath>
#include <gtest/gtest.h>
#include <opencv2/aruco.hpp>

namespace coopdyna {
namespace {

RobotMarkerConfig arucoRobots(int n, int firstMarker = 0) {
    RobotMarkerConfig c;
    c.marker.arucoDictionary = "DICT_4X4_50";
    c.marker.arucoSide = 0.09;
    for (int i = 0; i < n; ++i)
        c.robots.push_back({i + 1, "r" + std::to_string(i + 1), {}, {}, firstMarker + i});
    return c;
}

std::string configError(const std::string& marker, const std::string& robots) {
    return robotMarkerConfigFromJson(
               QByteArray::fromStdString(R"({"marker":)" + marker + R"(,"robots":)" + robots + "}"),
               "r.json")
        .error;
}

TEST(ArucoConfig, ReadsTheArucoFormAndRoundTrips) {
    const RobotConfigLoad load = robotMarkerConfigFromJson(
        R"({"marker": {"aruco_dictionary": "DICT_4X4_50", "aruco_side_m": 0.09},
            "robots": [{"id": 1, "name": "a", "aruco_id": 7}, {"id": 2, "name": "b", "aruco_id": 3}]})",
        "r.json");
    ASSERT_TRUE(load.config) << load.error;
    EXPECT_TRUE(load.config->usesAruco());
    EXPECT_EQ(load.config->robots[0].arucoId, 7);
    EXPECT_DOUBLE_EQ(load.config->marker.arucoSide, 0.09);
    const RobotConfigLoad back =
        robotMarkerConfigFromJson(robotMarkerConfigToJson(*load.config), "again");
    ASSERT_TRUE(back.config) << back.error;
    EXPECT_EQ(back.config->marker.arucoDictionary, "DICT_4X4_50");
    EXPECT_EQ(back.config->robots[1].arucoId, 3);
}

TEST(ArucoConfig, RefusesBadInputNamingTheField) {
    const std::string m = R"({"aruco_dictionary":"DICT_4X4_50","aruco_side_m":0.09})";
    EXPECT_EQ(configError(m, R"([{"id":1,"name":"a","aruco_id":0}])"), "");
    EXPECT_EQ(configError(m, R"([{"id":1,"name":"a"}])"),
              "r.json: robots[0].aruco_id is missing (marker.aruco_dictionary is set)");
    EXPECT_EQ(configError(m, R"([{"id":1,"name":"a","aruco_id":50}])"),
              "r.json: robots[0].aruco_id must be a whole number 0..49 (DICT_4X4_50)");
    EXPECT_EQ(configError(m, R"([{"id":1,"name":"a","aruco_id":1.5}])"),
              "r.json: robots[0].aruco_id must be a whole number 0..49 (DICT_4X4_50)");
    EXPECT_EQ(
        configError(m, R"([{"id":1,"name":"a","aruco_id":4},{"id":2,"name":"b","aruco_id":4}])"),
        "r.json: robots[1].aruco_id 4 is already another robot's");
    EXPECT_EQ(configError(R"({"aruco_dictionary":"DICT_9X9_5","aruco_side_m":0.09})",
                          R"([{"id":1,"name":"a","aruco_id":0}])")
                  .rfind("r.json: marker.aruco_dictionary: unknown dictionary 'DICT_9X9_5' (known: "
                         "DICT_4X4_50, ",
                         0),
              0u);
    EXPECT_EQ(configError(R"({"aruco_dictionary":4})", R"([{"id":1,"name":"a","aruco_id":0}])"),
              "r.json: marker.aruco_dictionary must be a string (e.g. \"DICT_4X4_50\")");
    EXPECT_EQ(configError(R"({"aruco_dictionary":"DICT_4X4_50"})",
                          R"([{"id":1,"name":"a","aruco_id":0}])"),
              "r.json: marker.aruco_side_m is missing (the marker's side, metres)");
    EXPECT_EQ(configError(R"({"aruco_dictionary":"DICT_4X4_50","aruco_side_m":-1})",
                          R"([{"id":1,"name":"a","aruco_id":0}])"),
              "r.json: marker.aruco_side_m must be in (0, 10] metres");
    // A colour file with an aruco_id is a mix-up, not silently colour.
    EXPECT_EQ(
        configError(
            R"({"body_diameter_m":0.1,"front_diameter_m":0.035,"front_offset_m":0.03})",
            R"([{"id":1,"name":"a","body_rgb":[40,80,220],"front_rgb":[240,220,30],"aruco_id":2}])"),
        "r.json: robots[0].aruco_id needs marker.aruco_dictionary");
}

TEST(ArucoConfig, DictionaryNamesAreOpenCvs) {
    for (const char* name : {"DICT_4X4_50", "DICT_6X6_250", "DICT_APRILTAG_36h11"}) {
        const auto info = arucoDictionaryByName(name);
        ASSERT_TRUE(info) << name;
        EXPECT_EQ(cv::aruco::getPredefinedDictionary(info->cvId)->bytesList.rows, info->markers)
            << name;
    }
    EXPECT_FALSE(arucoDictionaryByName("dict_4x4_50"));
}

struct PoseErrors {
    int frames = 0;
    int found = 0;
    double sumPos = 0;
    double sumHeading = 0;
    double worstPos = 0;
    double positionRms() const { return std::sqrt(sumPos / std::max(1, found)); }
    double headingRmsDeg() const { return std::sqrt(sumHeading / std::max(1, found)) * 180 / M_PI; }
};

// Sixteen robots placed on a grid that covers the arena to its corner cells, moving a little and
// turning every frame.
PoseErrors sweepArena(const SimulatedCamera& camera, MarkerTracker& tracker, int frames) {
    PoseErrors e;
    const Maze& maze = camera.maze();
    const double w = maze.cols() * maze.cellSide(), h = maze.rows() * maze.cellSide();
    for (int k = 0; k < frames; ++k) {
        std::vector<GroundPose> truth;
        for (int i = 0; i < 16; ++i) {
            const double fx = (i % 4) / 3.0, fy = (i / 4) / 3.0;
            const double x = 0.09 + fx * (w - 0.18) + 0.01 * std::sin(0.2 * k + i);
            const double y = 0.09 + fy * (h - 0.18) + 0.01 * std::cos(0.2 * k + i);
            truth.push_back({x, y, wrapAngle(0.37 * k + 0.7 * i)});
        }
        const double t = k / 30.0;
        const auto seen = tracker.track(camera.render(truth, t), t);
        for (std::size_t i = 0; i < seen.size(); ++i) {
            ++e.frames;
            if (!seen[i].found) continue;
            ++e.found;
            const double d = std::hypot(seen[i].pose.x - truth[i].x, seen[i].pose.y - truth[i].y);
            e.sumPos += d * d;
            e.worstPos = std::max(e.worstPos, d);
            const double a = wrapAngle(seen[i].pose.heading - truth[i].heading);
            e.sumHeading += a * a;
        }
    }
    return e;
}

SimulatedCameraOptions hard(double k1) {
    SimulatedCameraOptions o;
    o.noiseSigma = 4;
    o.lightingAmplitude = 0.2;
    o.lightingPeriodS = 2;
    o.lensK1 = k1;
    o.seed = 3;
    return o;
}

TEST(ArucoTracker, FindsSixteenRobotsOverTheWholeArena) {
    const SimulatedCamera camera(Maze(6, 9, 0.25), arucoRobots(16), hard(0));
    MarkerTracker tracker(camera.markers(), camera.groundMap());
    const PoseErrors e = sweepArena(camera, tracker, 20);
    EXPECT_GE(e.found, e.frames * 99 / 100) << e.found << " of " << e.frames;
    EXPECT_LT(e.positionRms(), 0.003);
    EXPECT_LT(e.headingRmsDeg(), 1.5);
    EXPECT_GT(tracker.localSearches(), 0); // found robots are looked for locally
}

TEST(ArucoTracker, ThroughAWideAngleLensWithItsModel) {
    const SimulatedCamera camera(Maze(6, 9, 0.25), arucoRobots(16), hard(-0.2));
    MarkerTracker withLens(camera.markers(), camera.groundMap());
    const PoseErrors e = sweepArena(camera, withLens, 20);
    EXPECT_GE(e.found, e.frames * 99 / 100) << e.found << " of " << e.frames;
    EXPECT_LT(e.positionRms(), 0.005);
    EXPECT_LT(e.headingRmsDeg(), 2.0);
    // The same frames read through the ideal homography alone, as if the lens were not known:
    // centimetres off.
    MarkerTracker plain(camera.markers(), camera.homography());
    const PoseErrors p = sweepArena(camera, plain, 5);
    EXPECT_GT(p.positionRms(), 0.02);
}

TEST(ArucoTracker, IgnoresUnknownIdsAndReportsEachConfiguredRobot) {
    // The scene holds markers 0..3; the tracker knows only 2 and 3 (as robots 7 and 8).
    const SimulatedCamera camera(Maze(6, 9, 0.25), arucoRobots(4), hard(0));
    RobotMarkerConfig known = arucoRobots(2, 2);
    known.robots[0].id = 7;
    known.robots[1].id = 8;
    MarkerTracker tracker(known, camera.groundMap());
    const std::vector<GroundPose> truth{
        {0.4, 0.4, 0}, {1.0, 0.4, 1}, {0.4, 1.0, 2}, {1.8, 1.2, -1}};
    const auto seen = tracker.track(camera.render(truth, 0), 0);
    ASSERT_EQ(seen.size(), 2u);
    EXPECT_EQ(seen[0].id, 7);
    ASSERT_TRUE(seen[0].found);
    ASSERT_TRUE(seen[1].found);
    EXPECT_NEAR(seen[0].pose.x, 0.4, 0.005);
    EXPECT_NEAR(seen[0].pose.y, 1.0, 0.005);
    EXPECT_NEAR(seen[1].pose.x, 1.8, 0.005);
    EXPECT_NEAR(wrapAngle(seen[1].pose.heading + 1), 0, 0.05);
    // A robot whose marker is not in view is reported not found.
    const auto none = tracker.track(camera.render({truth[0], truth[1]}, 0.1), 0.1);
    EXPECT_FALSE(none[0].found);
    EXPECT_FALSE(none[1].found);
}

} // namespace
} // namespace coopdyna
