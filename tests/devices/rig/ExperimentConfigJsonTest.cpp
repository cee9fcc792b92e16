// The one JSON schema of ExperimentConfig (devices/files/ExperimentConfigJson.h): what the session
// writes reads back equal, every missing or bad key is named, and the saved settings fall back to
// the defaults key by key.
#include "files/ExperimentConfigJson.h"

#include <gtest/gtest.h>

using namespace coopdyna;

namespace {

ExperimentConfig unusual() {
    ExperimentConfig c;
    c.mode = ExperimentMode::Cooperative;
    c.robots = 5;
    c.trials = 7;
    c.runs = 3;
    c.seed = 18446744073709551557ull; // a 64-bit seed survives (a string in the JSON)
    c.loss = 0.25;
    c.noise = 0.125;
    c.maxSteps = 4321;
    c.deadlock = "random";
    c.params.planner = "prioritized";
    c.params.alpha = 2.5;
    c.params.beta = 0.2;
    c.params.gamma = 0.8;
    c.params.planningSteps = 17;
    c.params.stepCost = 0.02;
    c.params.policyLimit = 6.0;
    c.params.revisitScale = 2.0;
    c.params.plannerOptions.set("epsilon", "0.3");
    c.params.plannerOptions.set("priority-threshold", "0.01");
    c.params.keepDeadEnds = false;
    return c;
}

} // namespace

TEST(ExperimentConfigJson, ASessionRoundTripKeepsEverySetting) {
    const ExperimentConfig c = unusual();
    QString error;
    const auto back = experimentConfigFromJson(experimentConfigToJson(c, ConfigJsonKeys::Session),
                                               ConfigJsonKeys::Session, error);
    ASSERT_TRUE(back) << error.toStdString();
    EXPECT_EQ(experimentConfigToJson(*back, ConfigJsonKeys::Session),
              experimentConfigToJson(c, ConfigJsonKeys::Session));
    EXPECT_EQ(back->seed, c.seed);
    EXPECT_EQ(back->params.planner, "prioritized");
    EXPECT_FALSE(back->params.keepDeadEnds);
    EXPECT_EQ(back->runs, 3);
}

TEST(ExperimentConfigJson, TheParametersKeysAreASubsetAndTheSessionNeedsTheRest) {
    const QJsonObject params = experimentConfigToJson(unusual(), ConfigJsonKeys::Parameters);
    EXPECT_TRUE(params.contains("planner") && params.contains("seed") &&
                params.contains("max-steps"));
    EXPECT_FALSE(params.contains("runs") || params.contains("keep-dead-ends"));
    // Every planner's parameters are in both (PlannerRegistry), under the file's spelling.
    EXPECT_EQ(params.value("epsilon").toDouble(), 0.3);
    EXPECT_EQ(params.value("priority-threshold").toDouble(), 0.01);
    QString error;
    EXPECT_TRUE(experimentConfigFromJson(params, ConfigJsonKeys::Parameters, error));
    EXPECT_FALSE(experimentConfigFromJson(params, ConfigJsonKeys::Session, error));
    EXPECT_EQ(error, "'runs' is missing or invalid");
}

TEST(ExperimentConfigJson, TheFirstBadKeyIsNamedAndValidateHasTheLastWord) {
    QJsonObject json = experimentConfigToJson(unusual(), ConfigJsonKeys::Session);
    QString error;
    json["trials"] = 2.5;
    EXPECT_FALSE(experimentConfigFromJson(json, ConfigJsonKeys::Session, error));
    EXPECT_EQ(error, "'trials' is missing or invalid");
    json["trials"] = 4;
    json["seed"] = 12; // a number, not the string the schema writes
    EXPECT_FALSE(experimentConfigFromJson(json, ConfigJsonKeys::Session, error));
    EXPECT_EQ(error, "'seed' is missing or invalid");
    json["seed"] = "12";
    json["planner"] = "fastest";
    EXPECT_FALSE(experimentConfigFromJson(json, ConfigJsonKeys::Session, error));
    EXPECT_EQ(error, "'planner' is missing or invalid");
    json["planner"] = "dyna-pi";
    json["gamma"] = 3.0; // well-formed, but not a discount
    EXPECT_FALSE(experimentConfigFromJson(json, ConfigJsonKeys::Session, error));
    EXPECT_FALSE(error.contains("missing")) << error.toStdString();
}

TEST(ExperimentConfigJson, SavedSettingsKeepTheDefaultsOfWhatIsMissingOrBad) {
    ExperimentConfig d;
    applyRulesPreset(RulesPreset::Project, d); // the front ends' defaults
    const ExperimentConfig a =
        experimentConfigFromJsonOrDefaults(QJsonObject{{"trials", 9}, {"alpha", "x"}});
    EXPECT_EQ(a.trials, 9);
    EXPECT_EQ(a.params.alpha, d.params.alpha);
    EXPECT_EQ(a.robots, d.robots);
    // Missing: the project's planner (a missing gamma_auto is an older file's fixed gamma, below).
    EXPECT_EQ(a.params.planner, d.params.planner);
    // A whole that validate() refuses gives the defaults.
    const ExperimentConfig b = experimentConfigFromJsonOrDefaults(QJsonObject{{"trials", -3}});
    EXPECT_EQ(b.trials, d.trials);
    EXPECT_EQ(b.params.planner, d.params.planner);
}

// `--gamma auto` travels as gamma_auto; a file written before it had its gamma as given.
TEST(ExperimentConfigJson, GammaAutoIsKeptAndOlderFilesHaveTheirGamma) {
    ExperimentConfig c = unusual();
    c.params.autoGamma = true;
    QJsonObject json = experimentConfigToJson(c, ConfigJsonKeys::Session);
    EXPECT_EQ(json.value("gamma-auto"), QJsonValue(true));
    QString error;
    auto back = experimentConfigFromJson(json, ConfigJsonKeys::Session, error);
    ASSERT_TRUE(back) << error.toStdString();
    EXPECT_TRUE(back->params.autoGamma);
    json.remove("gamma-auto");
    back = experimentConfigFromJson(json, ConfigJsonKeys::Session, error);
    ASSERT_TRUE(back) << error.toStdString();
    EXPECT_FALSE(back->params.autoGamma);
    EXPECT_EQ(back->params.gamma, 0.8);
    json["gamma-auto"] = "yes";
    EXPECT_FALSE(experimentConfigFromJson(json, ConfigJsonKeys::Session, error));
    EXPECT_EQ(error, "'gamma-auto' is missing or invalid");
}

// `--planning auto` and its cap survive a session; a file written before them planned K fixed, and
// a bad mode is named.
TEST(ExperimentConfigJson, PlanningAutoIsKeptAndOlderFilesPlanKFixed) {
    ExperimentConfig c = unusual();
    c.planning = PlanningMode::Auto;
    c.planningCap = 25000;
    QString error;
    QJsonObject json = experimentConfigToJson(c, ConfigJsonKeys::Session);
    EXPECT_EQ(json.value("planning").toString(), "auto");
    auto back = experimentConfigFromJson(json, ConfigJsonKeys::Session, error);
    ASSERT_TRUE(back) << error.toStdString();
    EXPECT_EQ(back->planning, PlanningMode::Auto);
    EXPECT_EQ(back->planningCap, 25000);
    json.remove("planning");
    json.remove("planning-cap");
    back = experimentConfigFromJson(json, ConfigJsonKeys::Session, error);
    ASSERT_TRUE(back) << error.toStdString();
    EXPECT_EQ(back->planning, PlanningMode::Fixed);
    EXPECT_EQ(back->planningCap, ExperimentConfig{}.planningCap);
    json.insert("planning", "sometimes");
    EXPECT_FALSE(experimentConfigFromJson(json, ConfigJsonKeys::Session, error));
    EXPECT_EQ(error, "'planning' is missing or invalid");
}

// Prioritized sweeping's policy rule and dyna-pi's free-space rule survive a session and the
// parameters; a file written before the keys gets the sweep rule of the preset its other rules
// belong to (td with the paper's sharing, else values) and free space auto (nothing changes with
// fixed K), and a bad value is named.
TEST(ExperimentConfigJson, SweepPolicyAndFreeSpaceAreKeptAndOlderFilesFollowTheirPreset) {
    ExperimentConfig c = unusual();
    c.params.plannerOptions.set("sweep-policy", "td");
    c.freeSpace = FreeSpaceRule::On;
    QString error;
    for (ConfigJsonKeys keys : {ConfigJsonKeys::Session, ConfigJsonKeys::Parameters}) {
        const QJsonObject json = experimentConfigToJson(c, keys);
        EXPECT_EQ(json.value("sweep-policy").toString(), "td");
        EXPECT_EQ(json.value("free-space").toString(), "on");
        const auto back = experimentConfigFromJson(json, keys, error);
        ASSERT_TRUE(back) << error.toStdString();
        EXPECT_EQ(*back->params.plannerOptions.find("sweep-policy"), "td");
        EXPECT_EQ(back->freeSpace, FreeSpaceRule::On);
    }
    QJsonObject older = experimentConfigToJson(c, ConfigJsonKeys::Session);
    older.remove("sweep-policy");
    older.remove("free-space");
    auto back = experimentConfigFromJson(older, ConfigJsonKeys::Session, error);
    ASSERT_TRUE(back) << error.toStdString();
    EXPECT_EQ(*back->params.plannerOptions.find("sweep-policy"), "values"); // project sharing
    EXPECT_EQ(back->freeSpace, FreeSpaceRule::Auto);
    ExperimentConfig paper = unusual();
    applyRulesPreset(RulesPreset::Paper, paper);
    QJsonObject olderPaper = experimentConfigToJson(paper, ConfigJsonKeys::Session);
    olderPaper.remove("sweep-policy");
    olderPaper.remove("free-space");
    back = experimentConfigFromJson(olderPaper, ConfigJsonKeys::Session, error);
    ASSERT_TRUE(back) << error.toStdString();
    EXPECT_EQ(*back->params.plannerOptions.find("sweep-policy"), "td");
    EXPECT_EQ(back->freeSpace, FreeSpaceRule::Auto);
    older.insert("sweep-policy", "greedy");
    EXPECT_FALSE(experimentConfigFromJson(older, ConfigJsonKeys::Session, error));
    EXPECT_EQ(error, "'sweep-policy' is missing or invalid");
    older.insert("sweep-policy", "values");
    older.insert("free-space", true);
    EXPECT_FALSE(experimentConfigFromJson(older, ConfigJsonKeys::Session, error));
    EXPECT_EQ(error, "'free-space' is missing or invalid");
}

// One spelling of each key everywhere (issue 26): the files' keys are the command line's and the
// sweep JSON's ("planning-steps"), and a file written before, with '_', reads back the same.
TEST(ExperimentConfigJson, KeysAreSpelledAsOnTheCommandLineAndOldUnderscoreFilesStillLoad) {
    const ExperimentConfig c = unusual();
    const QJsonObject json = experimentConfigToJson(c, ConfigJsonKeys::Session);
    for (const QString& key : json.keys())
        EXPECT_FALSE(key.contains('_')) << key.toStdString();
    EXPECT_EQ(json.value("planning-steps").toInt(), 17);
    EXPECT_EQ(json.value("step-cost").toDouble(), 0.02);
    QJsonObject old;
    for (auto it = json.begin(); it != json.end(); ++it)
        old.insert(QString(it.key()).replace('-', '_'), it.value());
    ASSERT_TRUE(old.contains("planning_steps") && old.contains("priority_threshold"));
    QString error;
    const auto back = experimentConfigFromJson(old, ConfigJsonKeys::Session, error);
    ASSERT_TRUE(back) << error.toStdString();
    EXPECT_EQ(experimentConfigToJson(*back, ConfigJsonKeys::Session), json);
    // A bad value under the old spelling is named by the key as it is spelled now.
    old["planning_steps"] = "many";
    EXPECT_FALSE(experimentConfigFromJson(old, ConfigJsonKeys::Session, error));
    EXPECT_EQ(error, "'planning-steps' is missing or invalid");
}
