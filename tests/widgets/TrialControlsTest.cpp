// The trial controls: settings round-trip, mode and team size stay consistent, buttons follow the
// state.
#include "TrialControlsPanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTest>
#include <cmath>

using namespace coopdyna;

class TrialControlsTest : public QObject {
    Q_OBJECT

private slots:
    void settingsRoundTrip() {
        TrialControlsPanel panel;
        ExperimentConfig c;
        c.mode = ExperimentMode::Cooperative;
        c.robots = 5;
        c.trials = 12;
        c.params.alpha = 2.5;
        c.params.beta = 0.2;
        c.params.gamma = 0.8;
        c.params.planningSteps = 40;
        c.params.stepCost = 0.05;
        c.loss = 0.3;
        c.noise = 0.5;
        c.deadlock = "random";
        c.seed = 99;
        c.maxSteps = 5000;
        panel.setConfig(c);
        const ExperimentConfig back = panel.config();
        QCOMPARE(back.robots, 5);
        QCOMPARE(back.trials, 12);
        QCOMPARE(back.params.alpha, 2.5);
        QCOMPARE(back.params.planningSteps, 40);
        QCOMPARE(back.loss, 0.3);
        QCOMPARE(back.deadlock, "random");
        QCOMPARE(back.seed, std::uint64_t(99));
        QCOMPARE(back.maxSteps, 5000);
        QVERIFY(!validate(back).has_value());
    }

    // γ auto (the default) shows the value for the maze's size and is not editable; unticked, the
    // typed value is used.
    void autoGammaShowsTheEffectiveValue() {
        TrialControlsPanel panel;
        QVERIFY(panel.config().params.autoGamma);
        panel.setMazeShape(32, 32);
        QDoubleSpinBox* gamma = nullptr;
        for (auto* box : panel.findChildren<QDoubleSpinBox*>())
            if (box->toolTip() == QStringLiteral("Discount")) gamma = box;
        QVERIFY(gamma != nullptr);
        QCOMPARE(gamma->value(), 0.9844);
        QVERIFY(!gamma->isEnabled());
        panel.setMazeShape(6, 9);
        QCOMPARE(gamma->value(), 0.9333);
        ExperimentConfig c;
        c.params.gamma = 0.8;
        panel.setConfig(c); // autoGamma false
        QVERIFY(gamma->isEnabled());
        QCOMPARE(panel.config().params.gamma, 0.8);
        QVERIFY(!panel.config().params.autoGamma);
    }

    // The rules preset: "Paper (literal)" gives what --rules paper gives, the fields show it, a
    // changed field makes the settings Custom (the other rules stay), "Project" goes back.
    void rulesPresetSetsEveryRuleAndFollowsEdits() {
        TrialControlsPanel panel;
        ExperimentConfig team;
        applyRulesPreset(RulesPreset::Project, team);
        team.robots = 3;
        panel.setConfig(team);
        auto* rules = panel.findChild<QComboBox*>(QStringLiteral("rulesPreset"));
        QVERIFY(rules);
        QCOMPARE(panel.rulesPreset(), QStringLiteral("Project"));
        rules->setCurrentIndex(rules->findText(QStringLiteral("Paper (literal)")));
        ExperimentConfig expected = team;
        applyRulesPreset(RulesPreset::Paper, expected);
        ExperimentConfig c = panel.config();
        QCOMPARE(c.params.stepCost, 0.0);
        QVERIFY(std::isinf(c.params.policyLimit));
        QCOMPARE(c.params.revisitScale, 0.0);
        QCOMPARE(c.params.keepDeadEnds, false);
        QCOMPARE(c.params.sharing, SharingRule::Paper);
        QCOMPARE(c.params.markFreeOnReceipt, false);
        QCOMPARE(c.deadlock, "random");
        QCOMPARE(c.deadlockEvents, DeadlockEvents::Paper);
        QCOMPARE(c.params.gamma, 0.9);
        QVERIFY(!c.params.autoGamma); // the paper's 0.9, whatever the maze
        auto* autoBox = panel.findChild<QCheckBox*>(QStringLiteral("gammaAuto"));
        QVERIFY(autoBox);
        QVERIFY(!autoBox->isChecked());
        QCOMPARE(c.robots, 3); // the team is not a rule
        QVERIFY(!validate(c).has_value());
        // The visible field shows the preset's value; editing it makes the settings Custom.
        const auto boxes = panel.findChildren<QDoubleSpinBox*>();
        QDoubleSpinBox* cost = nullptr;
        for (QDoubleSpinBox* b : boxes)
            if (b->toolTip().startsWith(QStringLiteral("Reward -cost"))) cost = b;
        QVERIFY(cost);
        QCOMPARE(cost->value(), 0.0);
        cost->setValue(0.01);
        QCOMPARE(panel.rulesPreset(), QStringLiteral("Custom"));
        c = panel.config();
        QCOMPARE(c.params.stepCost, 0.01);
        QVERIFY(std::isinf(c.params.policyLimit)); // the paper's other rules stay
        QCOMPARE(c.params.sharing, SharingRule::Paper);
        // Back to the paper's value: it is the paper again.
        cost->setValue(0.0);
        QCOMPARE(panel.rulesPreset(), QStringLiteral("Paper (literal)"));
        rules->setCurrentIndex(rules->findText(QStringLiteral("Project")));
        c = panel.config();
        QVERIFY(c.params.autoGamma);
        QVERIFY(autoBox->isChecked());
        QCOMPARE(c.params.stepCost, 0.01);
        QCOMPARE(c.params.policyLimit, 8.0);
        QCOMPARE(c.params.sharing, SharingRule::Oriented);
        QCOMPARE(c.deadlock, "yield");
        QCOMPARE(c.deadlockEvents, DeadlockEvents::Extended);
        QCOMPARE(c.params.planner, std::string("prioritized")); // the project's best
        // A config given to the panel shows its preset.
        ExperimentConfig paper;
        applyRulesPreset(RulesPreset::Paper, paper);
        panel.setConfig(paper);
        QCOMPARE(panel.rulesPreset(), QStringLiteral("Paper (literal)"));
        QVERIFY(std::isinf(panel.config().params.policyLimit));
    }

    // The sweep policy (prioritized sweeping's rule) is a field: it round-trips, follows the rules
    // preset (paper: td, project: values), is only editable with the prioritized planner, and a
    // change makes the settings Custom.
    // Choosing a planner gives its own learning parameters, as on the command line and in sweeps
    // (PlannerInfo::learningDefaults): Dyna-Q the textbook's alpha 0.1, gamma 0.95 and no step
    // cost; back to prioritized sweeping (the project's), the project preset's alpha 4, gamma auto
    // and step cost 0.01, and the settings are the project's again.
    void choosingAPlannerGivesItsOwnLearningParameters() {
        TrialControlsPanel panel;
        QCOMPARE(panel.rulesPreset(), QStringLiteral("Project")); // the panel's default
        QCOMPARE(panel.config().params.planner, std::string("prioritized"));
        auto* planner = panel.findChildren<QComboBox*>().value(0);
        for (QComboBox* box : panel.findChildren<QComboBox*>())
            if (box->findData(QStringLiteral("dyna-q")) >= 0) planner = box;
        QVERIFY(planner && planner->findData(QStringLiteral("dyna-q")) >= 0);
        const int dynaQ = planner->findData(QStringLiteral("dyna-q"));
        planner->setCurrentIndex(dynaQ);
        emit planner->activated(dynaQ);
        ExperimentConfig got = panel.config();
        QCOMPARE(got.params.planner, std::string("dyna-q"));
        QCOMPARE(got.params.alpha, 0.1);
        QCOMPARE(got.params.gamma, 0.95);
        QVERIFY(!got.params.autoGamma);
        QCOMPARE(got.params.stepCost, 0.0);
        const int prioritized = planner->findData(QStringLiteral("prioritized"));
        planner->setCurrentIndex(prioritized);
        emit planner->activated(prioritized);
        got = panel.config();
        QCOMPARE(got.params.alpha, 4.0);
        QVERIFY(got.params.autoGamma);
        QCOMPARE(got.params.stepCost, 0.01);
        QCOMPARE(panel.rulesPreset(), QStringLiteral("Project"));
        // Dyna-PI with the project's other rules is not the project's preset.
        const int dynaPi = planner->findData(QStringLiteral("dyna-pi"));
        planner->setCurrentIndex(dynaPi);
        emit planner->activated(dynaPi);
        QCOMPARE(panel.config().params.alpha, 4.0);
        QCOMPARE(panel.rulesPreset(), QStringLiteral("Custom"));
    }

    // The speed list reads as English: "1 tick/s", then "2 ticks/s" ... "As fast as possible".
    void theSpeedsAreWordedForTheirNumber() {
        TrialControlsPanel panel;
        QComboBox* speed = nullptr;
        for (QComboBox* box : panel.findChildren<QComboBox*>())
            if (box->findText(QStringLiteral("As fast as possible")) >= 0) speed = box;
        QVERIFY(speed);
        QCOMPARE(speed->itemText(0), QStringLiteral("1 tick/s"));
        QCOMPARE(speed->itemText(1), QStringLiteral("2 ticks/s"));
        QCOMPARE(speed->itemText(speed->count() - 1), QStringLiteral("As fast as possible"));
    }

    void sweepPolicyIsAFieldThatFollowsThePreset() {
        TrialControlsPanel panel;
        auto* sweep = panel.findChild<QComboBox*>(QStringLiteral("sweepPolicy"));
        QVERIFY(sweep);
        QCOMPARE(*panel.config().params.plannerOptions.find("sweep-policy"), "values");
        QVERIFY(sweep->isEnabled()); // the default planner is prioritized sweeping
        ExperimentConfig dynaPi;
        dynaPi.params.planner = "dyna-pi";
        panel.setConfig(dynaPi);
        QVERIFY(!sweep->isEnabled()); // dyna-pi: the rule does not apply
        ExperimentConfig c;
        c.params.autoGamma = true;
        c.params.planner = "prioritized";
        c.params.plannerOptions.set("sweep-policy", "td");
        c.freeSpace = FreeSpaceRule::On;
        panel.setConfig(c);
        QVERIFY(sweep->isEnabled());
        QCOMPARE(*panel.config().params.plannerOptions.find("sweep-policy"), "td");
        QCOMPARE(panel.config().freeSpace, FreeSpaceRule::On); // kept, though not a field
        QCOMPARE(panel.rulesPreset(), QStringLiteral("Custom"));
        auto* rules = panel.findChild<QComboBox*>(QStringLiteral("rulesPreset"));
        rules->setCurrentIndex(rules->findText(QStringLiteral("Paper (literal)")));
        QCOMPARE(*panel.config().params.plannerOptions.find("sweep-policy"), "td");
        rules->setCurrentIndex(rules->findText(QStringLiteral("Project")));
        QCOMPARE(*panel.config().params.plannerOptions.find("sweep-policy"), "values");
        QCOMPARE(panel.config().freeSpace, FreeSpaceRule::Auto);
        QCOMPARE(panel.rulesPreset(), QStringLiteral("Project"));
        sweep->setCurrentIndex(sweep->findData(QStringLiteral("td")));
        QCOMPARE(*panel.config().params.plannerOptions.find("sweep-policy"), "td");
        QCOMPARE(panel.rulesPreset(), QStringLiteral("Custom"));
    }

    // Every number field refuses what is out of its range or not a number as it is typed: whatever
    // the operator types, the settings the panel gives are valid (validate() finds nothing).
    void typedOutOfRangeOrGarbageValuesNeverMakeInvalidSettings() {
        TrialControlsPanel panel;
        panel.show();
        QVERIFY(QTest::qWaitForWindowExposed(&panel));
        ExperimentConfig team;
        team.mode = ExperimentMode::Cooperative;
        team.robots = 4;
        panel.setConfig(team);
        const QList<QAbstractSpinBox*> fields = panel.findChildren<QAbstractSpinBox*>();
        QVERIFY(fields.size() >= 8);
        for (const char* typed : {"99999999999", "-5", "abc", "1e400", "65", "0"}) {
            for (QAbstractSpinBox* field : fields) {
                if (!field->isEnabled()) continue;
                field->setFocus();
                field->selectAll();
                QTest::keyClicks(field, QString::fromLatin1(typed));
                QTest::keyClick(field, Qt::Key_Return);
                field->clearFocus(); // editingFinished: the field settles on a value in its range
            }
            const ExperimentConfig c = panel.config();
            const auto problem = validate(c);
            QVERIFY2(!problem.has_value(),
                     (std::string("after typing ") + typed + ": " + problem.value_or("")).c_str());
            QVERIFY(c.robots >= 1 && c.robots <= 64);
            if (QByteArray(typed) == "65")
                QCOMPARE(c.seed, std::uint64_t(65)); // the keys did arrive
        }
    }

    void aSingleRobotModeRunsOneRobotAndATeamIsCooperative() {
        TrialControlsPanel panel;
        ExperimentConfig c;
        c.mode = ExperimentMode::Symmetric;
        c.robots = 1;
        panel.setConfig(c);
        QCOMPARE(panel.config().robots, 1);
        // The operator asks for a team in a single-robot mode: the team wins, as cooperative.
        auto* robots = panel.findChildren<QSpinBox*>().front();
        robots->setValue(3);
        QCOMPARE(panel.config().robots, 3);
        QCOMPARE(panel.config().mode, ExperimentMode::Cooperative);
        QVERIFY(!validate(panel.config()).has_value());
        // And back to a single-robot mode: one robot.
        c.mode = ExperimentMode::Dyna;
        c.robots = 1;
        panel.setConfig(c);
        QCOMPARE(panel.config().robots, 1);
        QCOMPARE(panel.config().mode, ExperimentMode::Dyna);
    }

    void buttonsFollowTheEngineState() {
        TrialControlsPanel panel;
        QSignalSpy estop(&panel, &TrialControlsPanel::emergencyStopClicked);
        panel.setEngineState(EngineState::Running);
        QVERIFY(panel.emergencyStopButton()->isEnabled());
        QTest::mouseClick(panel.emergencyStopButton(), Qt::LeftButton);
        QCOMPARE(estop.count(), 1);
        const auto buttons = panel.findChildren<QPushButton*>();
        auto byText = [&](const QString& t) -> QPushButton* {
            for (QPushButton* b : buttons)
                if (b->text() == t) return b;
            return nullptr;
        };
        QVERIFY(byText("Pause") && byText("Pause")->isEnabled());
        QVERIFY(byText("Start") && !byText("Start")->isEnabled());
        panel.setEngineState(EngineState::Paused);
        QVERIFY(byText("Resume") && byText("Resume")->isEnabled());
        QVERIFY(!byText("Pause")->isEnabled());
        panel.setEngineState(EngineState::Stopped);
        QVERIFY(byText("Start")->isEnabled());
        QVERIFY(!byText("Stop")->isEnabled());
        QVERIFY(panel.emergencyStopButton()->isEnabled()); // E-STOP is never disabled
    }
};

QTEST_MAIN(TrialControlsTest)
#include "TrialControlsTest.moc"
