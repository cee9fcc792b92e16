#include "rig/RigConfigFile.h"

#include <gtest/gtest.h>

using namespace coopdyna;
using namespace coopdyna::rig;

TEST(RigConfigFile, ReadsTheKeysItIsGiven) {
    const auto load = parseRobotsConfig(R"({"physics": {"wheelBase": 0.1, "topSpeed": 0.3},
                                            "controller": {"kp": 0.9, "arrivalRadius": 0.02}})",
                                        "robots.json");
    ASSERT_TRUE(load.config) << load.error.toStdString();
    EXPECT_DOUBLE_EQ(load.config->physics.wheelBase, 0.1);
    EXPECT_DOUBLE_EQ(load.config->physics.topSpeed, 0.3);
    EXPECT_DOUBLE_EQ(load.config->physics.motorTau, sim::RobotPhysics{}.motorTau);
    EXPECT_DOUBLE_EQ(load.config->controller.kp, 0.9);
    EXPECT_DOUBLE_EQ(load.config->controller.arrivalRadius, 0.02);
}

TEST(RigConfigFile, NamesWhatIsWrong) {
    EXPECT_EQ(parseRobotsConfig("{\n  \"physics\": {\"wheelBase\": }\n}", "r.json").error.left(11),
              "r.json:2:29");
    EXPECT_EQ(parseRobotsConfig(R"({"physics": {"wheelbase": 0.1}})", "r.json").error,
              "r.json: unknown key \"physics.wheelbase\"");
    EXPECT_EQ(parseRobotsConfig(R"({"physics": {"topSpeed": "fast"}})", "r.json").error,
              "r.json: \"physics.topSpeed\" must be a number");
    EXPECT_EQ(parseRobotsConfig(R"({"controller": {"maxDifferential": 3}})", "r.json").error,
              "r.json: controller: max differential must be in (0, 1]");
    EXPECT_EQ(parseRobotsConfig(R"({"motors": {}})", "r.json").error,
              "r.json: unknown key \"motors\" (physics, controller, marker or robots)");
    EXPECT_TRUE(
        parseRobotsConfig(R"({"marker": {}, "robots": [], "physics": {}})", "r.json").config);
    EXPECT_FALSE(loadRobotsConfig("/nonexistent/robots.json").config);
}
