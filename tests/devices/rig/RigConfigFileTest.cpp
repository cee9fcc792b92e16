#include "rig/RigConfigFile.h"

#include "files/TextFileReader.h"

#include <QFile>
#include <QTemporaryDir>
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

namespace {

QString writeFile(const QTemporaryDir& dir, const QString& name, const QByteArray& text) {
    QFile f(dir.filePath(name));
    if (!f.open(QIODevice::WriteOnly)) return {};
    f.write(text);
    return f.fileName();
}

} // namespace

// The one robots-file loader of the GUI, the CLI and robotsim: one read (the 16 MiB input limit
// applies, where a raw readAll did not), physics and markers together, every problem named.
TEST(RigConfigFile, TheRobotsFileLoaderReadsPhysicsAndMarkersAtOnceWithinTheInputLimit) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString both =
        writeFile(dir, "both.json",
                  R"({"physics": {"topSpeed": 0.3}, "marker": {"body_diameter_m": 0.06,
            "front_diameter_m": 0.02, "front_offset_m": 0.015},
            "robots": [{"id": 1, "name": "blue", "body_rgb": [40, 80, 220],
                        "front_rgb": [240, 220, 30]},
                       {"id": 2, "name": "red", "body_rgb": [210, 40, 40],
                        "front_rgb": [240, 220, 30]},
                       {"id": 3, "name": "green", "body_rgb": [40, 180, 60],
                        "front_rgb": [240, 220, 30]}]})");
    const RobotsFileLoad a = loadRobotsFile(both);
    ASSERT_TRUE(a.config) << a.error.toStdString();
    EXPECT_DOUBLE_EQ(a.config->physics.topSpeed, 0.3);
    ASSERT_TRUE(a.markers);
    EXPECT_EQ(a.markers->robots.size(), 3u);

    const RobotsFileLoad b = loadRobotsFile(writeFile(dir, "physics.json", R"({"physics": {}})"));
    ASSERT_TRUE(b.config) << b.error.toStdString();
    EXPECT_FALSE(b.markers); // the caller keeps its default markers

    const RobotsFileLoad c =
        loadRobotsFile(writeFile(dir, "bad-markers.json", R"({"robots": [{"id": "one"}]})"));
    EXPECT_FALSE(c.config);
    EXPECT_TRUE(c.error.contains("bad-markers.json")) << c.error.toStdString();

    // Over the input limit: refused by name, not read whole into memory.
    QByteArray huge(static_cast<int>(kMaxInputFileBytes + 16), ' ');
    huge[0] = '{';
    huge[huge.size() - 1] = '}';
    const RobotsFileLoad d = loadRobotsFile(writeFile(dir, "huge.json", huge));
    EXPECT_FALSE(d.config);
    EXPECT_TRUE(d.error.contains("huge.json")) << d.error.toStdString();
    EXPECT_FALSE(loadRobotsFile(dir.filePath("missing.json")).config);
}
