#include "TrialControlsPanel.h"

#include "planners/PlannerRegistry.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QStyle>
#include <QVBoxLayout>
#include <algorithm>
#include <array>
#include <cmath>

namespace coopdyna {

namespace {

QDoubleSpinBox* doubleBox(double lo, double hi, double step, int decimals, const QString& tip) {
    auto* box = new QDoubleSpinBox;
    box->setRange(lo, hi);
    box->setSingleStep(step);
    box->setDecimals(decimals);
    box->setToolTip(tip);
    return box;
}

QSpinBox* intBox(int lo, int hi, const QString& tip) {
    auto* box = new QSpinBox;
    box->setRange(lo, hi);
    box->setToolTip(tip);
    return box;
}

constexpr std::array<double, 10> kSpeeds{1, 2, 5, 10, 20, 50, 100, 500, 2000, 0};

} // namespace

TrialControlsPanel::TrialControlsPanel(QWidget* parent) : QWidget(parent) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(6, 6, 6, 6);

    parameters_ = new QGroupBox(tr("Experiment"));
    auto* form = new QFormLayout(parameters_);
    form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
    rules_ = new QComboBox;
    rules_->addItem(tr("Project"), int(RulesPreset::Project));
    rules_->addItem(tr("Paper (literal)"), int(RulesPreset::Paper));
    rules_->addItem(tr("Custom"), -1);
    rules_->setObjectName(QStringLiteral("rulesPreset"));
    rules_->setToolTip(tr("Project: the project's rules (step cost, bounded policy, revisit rule, "
                          "dead ends kept, oriented sharing, the %1 deadlock rule). Paper "
                          "(literal): the paper as written, the same as --rules paper. Changing a "
                          "field makes it Custom (docs/paper-fidelity.md).")
                           .arg(QString::fromStdString(presetDeadlockRule(false))));
    mode_ = new QComboBox;
    mode_->addItem(tr("Dyna (classic)"), int(ExperimentMode::Dyna));
    mode_->addItem(tr("Symmetric"), int(ExperimentMode::Symmetric));
    mode_->addItem(tr("Cooperative symmetric"), int(ExperimentMode::Cooperative));
    mode_->setToolTip(tr("Section 2.1 (classic Dyna), 2.2 (symmetric) or 2.3 (cooperative)"));
    robots_ = intBox(1, 16, tr("Robots in the team (more than one: cooperative mode)"));
    trials_ = intBox(1, 1000, tr("Trials per robot; a trial is one trip to the goal and one back"));
    alpha_ = doubleBox(0.01, 100, 0.5, 2, tr("Policy step size"));
    beta_ = doubleBox(0.001, 1, 0.05, 3, tr("Evaluation step size"));
    gamma_ = doubleBox(0.0, 1.0, 0.05, 4, tr("Discount"));
    planning_ = intBox(0, 100000, tr("Hypothetical steps K per real step"));
    stepCost_ = doubleBox(0, 0.99, 0.01, 3,
                          tr("Reward -cost for each step that does not reach the target"));
    loss_ = doubleBox(0, 1, 0.05, 2, tr("Probability that a team message is lost"));
    noise_ = doubleBox(0, 10, 0.1, 2,
                       tr("Standard deviation of the noise added to shared policy values"));
    planner_ = new QComboBox;
    for (const PlannerInfo& info : registeredPlanners())
        planner_->addItem(QString::fromStdString(info.title), QString::fromStdString(info.name));
    planner_->setToolTip(
        tr("How each robot learns and spends its K hypothetical steps (docs/planners.md)"));
    deadlock_ = new QComboBox;
    for (const DeadlockRuleInfo& rule : registeredDeadlockRules()) {
        deadlock_->addItem(QString::fromStdString(rule.title), QString::fromStdString(rule.name));
        deadlock_->setItemData(deadlock_->count() - 1, QString::fromStdString(rule.help),
                               Qt::ToolTipRole);
    }
    seed_ = intBox(0, 2147483647, tr("Seed: the same seed gives the same run"));
    maxSteps_ = intBox(1, 100000000, tr("A leg that reaches this many steps ends the robot's run"));
    form->addRow(tr("Rules"), rules_);
    form->addRow(tr("Mode"), mode_);
    form->addRow(tr("Planner"), planner_);
    plannerForm_ = form;
    // Every planner's own parameters (PlannerRegistry), shown for the planner chosen.
    for (const PluginParameter& parameter : plannerParameters())
        addPlannerField(form, parameter);
    form->addRow(tr("Robots"), robots_);
    form->addRow(tr("Trials"), trials_);
    form->addRow(tr("α (policy)"), alpha_);
    form->addRow(tr("β (evaluation)"), beta_);
    autoGamma_ = new QCheckBox(tr("auto"));
    autoGamma_->setObjectName(QStringLiteral("gammaAuto"));
    autoGamma_->setToolTip(tr("From the maze's size: γ = 1 − 1/(rows + columns), at least 0.9; "
                              "the box shows the value the trial uses"));
    autoGamma_->setChecked(true);
    auto* gammaRow = new QWidget;
    auto* gammaLayout = new QHBoxLayout(gammaRow);
    gammaLayout->setContentsMargins(0, 0, 0, 0);
    gammaLayout->addWidget(gamma_, 1);
    gammaLayout->addWidget(autoGamma_);
    connect(autoGamma_, &QCheckBox::toggled, this, [this] { updateGamma(); });
    updateGamma();
    form->addRow(tr("γ (discount)"), gammaRow);
    form->addRow(tr("K (planning)"), planning_);
    form->addRow(tr("Step cost"), stepCost_);
    form->addRow(tr("Message loss"), loss_);
    form->addRow(tr("Value noise"), noise_);
    form->addRow(tr("Deadlock rule"), deadlock_);
    form->addRow(tr("Seed"), seed_);
    form->addRow(tr("Max steps / leg"), maxSteps_);
    layout->addWidget(parameters_);

    auto* run = new QGroupBox(tr("Run"));
    auto* grid = new QGridLayout(run);
    speed_ = new QComboBox;
    for (double s : kSpeeds)
        speed_->addItem(s == 1  ? tr("1 tick/s")
                        : s > 0 ? tr("%1 ticks/s").arg(s)
                                : tr("As fast as possible"),
                        s);
    speed_->setCurrentIndex(4);
    speed_->setToolTip(tr("Ticks per second of the grid executor"));
    runner_ = new QComboBox;
    runner_->addItem(tr("rig (simulated)"), int(Runner::Rig));
    runner_->addItem(tr("fast (grid)"), int(Runner::Grid));
    runner_->setToolTip(
        tr("Where the trial runs: the closed-loop rig (camera, radio, robots) or the "
           "grid executor (synchronous ticks, no robots)"));
    timeScale_ = doubleBox(0.1, 50, 1, 1, tr("Simulated rig: rig seconds per wall second"));
    timeScale_->setSuffix(tr(" × real time"));
    timeScale_->setValue(1.0);
    start_ = new QPushButton(style()->standardIcon(QStyle::SP_MediaPlay), tr("Start"));
    pause_ = new QPushButton(style()->standardIcon(QStyle::SP_MediaPause), tr("Pause"));
    step_ = new QPushButton(style()->standardIcon(QStyle::SP_MediaSkipForward), tr("Step"));
    stop_ = new QPushButton(style()->standardIcon(QStyle::SP_MediaStop), tr("Stop"));
    start_->setToolTip(tr("Start a new run, or resume a paused one (F5)"));
    pause_->setToolTip(tr("Pause the run (F6)"));
    step_->setToolTip(tr("One tick: every robot makes one real step (F7)"));
    stop_->setToolTip(tr("End the run (F8)"));
    estop_ = new QPushButton(tr("E-STOP"));
    estop_->setToolTip(tr("Emergency stop: stops every robot at once (Esc)"));
    estop_->setMinimumHeight(46);
    estop_->setStyleSheet(QStringLiteral(
        "QPushButton { background: #c62828; color: white; font-weight: bold; font-size: 16px;"
        " border: 2px solid #8e0000; border-radius: 6px; }"
        "QPushButton:pressed { background: #8e0000; }"));
    grid->addWidget(runner_, 0, 0, 1, 2);
    grid->addWidget(timeScale_, 1, 0, 1, 2);
    grid->addWidget(speed_, 2, 0, 1, 2);
    grid->addWidget(start_, 3, 0);
    grid->addWidget(pause_, 3, 1);
    grid->addWidget(step_, 4, 0);
    grid->addWidget(stop_, 4, 1);
    grid->addWidget(estop_, 5, 0, 1, 2);
    release_ = new QPushButton(tr("Release E-STOP…"));
    release_->setObjectName(QStringLiteral("release-estop"));
    release_->setToolTip(tr("The E-STOP holds the run: release it (asks first) and the run goes on "
                            "from where it stood; Stop (F8) ends it instead"));
    grid->addWidget(release_, 6, 0, 1, 2);
    acceptTracked_ = new QPushButton(tr("Go on from where they are"));
    acceptTracked_->setObjectName(QStringLiteral("accept-tracked"));
    acceptTracked_->setToolTip(
        tr("The trial waits for the robots to be put back in the ringed cells: instead, each "
           "agent goes on from the cell the camera sees its robot in"));
    acceptTracked_->setVisible(false);
    grid->addWidget(acceptTracked_, 7, 0, 1, 2);
    layout->addWidget(run);
    layout->addStretch(1);

    connect(start_, &QPushButton::clicked, this, &TrialControlsPanel::startClicked);
    connect(pause_, &QPushButton::clicked, this, &TrialControlsPanel::pauseClicked);
    connect(step_, &QPushButton::clicked, this, &TrialControlsPanel::stepClicked);
    connect(stop_, &QPushButton::clicked, this, &TrialControlsPanel::stopClicked);
    connect(estop_, &QPushButton::clicked, this, &TrialControlsPanel::emergencyStopClicked);
    connect(release_, &QPushButton::clicked, this, &TrialControlsPanel::releaseClicked);
    connect(acceptTracked_, &QPushButton::clicked, this, &TrialControlsPanel::acceptTrackedClicked);
    connect(speed_, &QComboBox::currentIndexChanged, this,
            [this] { emit speedChanged(ticksPerSecond()); });
    connect(mode_, &QComboBox::currentIndexChanged, this,
            &TrialControlsPanel::updateModeDependents);
    connect(runner_, &QComboBox::currentIndexChanged, this, [this] {
        updateModeDependents();
        emit runnerChanged(runner());
    });
    connect(timeScale_, &QDoubleSpinBox::valueChanged, this,
            &TrialControlsPanel::rigTimeScaleChanged);
    connect(robots_, &QSpinBox::valueChanged, this, [this](int n) {
        // A team is cooperative (section 2.3): asking for more robots picks that mode.
        if (n > 1 && mode_->currentData().toInt() != int(ExperimentMode::Cooperative))
            mode_->setCurrentIndex(mode_->findData(int(ExperimentMode::Cooperative)));
        updateModeDependents();
        emit robotsChanged(n);
    });

    connect(rules_, &QComboBox::currentIndexChanged, this,
            [this] { applyPreset(rules_->currentData().toInt()); });
    for (QDoubleSpinBox* box : {alpha_, beta_, gamma_, stepCost_})
        connect(box, &QDoubleSpinBox::valueChanged, this, &TrialControlsPanel::updatePresetLabel);
    connect(planning_, &QSpinBox::valueChanged, this, &TrialControlsPanel::updatePresetLabel);
    for (QComboBox* box : {planner_, deadlock_})
        connect(box, &QComboBox::currentIndexChanged, this, &TrialControlsPanel::updatePresetLabel);
    connect(planner_, &QComboBox::currentIndexChanged, this,
            &TrialControlsPanel::updateModeDependents);
    // Chosen by the operator: the planner's own alpha, gamma and step cost (Dyna-Q: the
    // textbook's), as on the command line and in sweeps; a planner without its own takes those of
    // the preset the other rules belong to (the paper's with the paper's sharing).
    connect(planner_, &QComboBox::activated, this, [this] {
        ExperimentConfig c = config();
        ExperimentConfig base = c;
        applyRulesPreset(c.params.sharing == SharingRule::Paper ? RulesPreset::Paper
                                                                : RulesPreset::Project,
                         base);
        c.params.alpha = base.params.alpha;
        c.params.gamma = base.params.gamma;
        c.params.autoGamma = base.params.autoGamma;
        c.params.stepCost = base.params.stepCost;
        applyPlannerDefaults(c.params, {});
        setConfig(c);
    });

    connect(autoGamma_, &QCheckBox::toggled, this, &TrialControlsPanel::updatePresetLabel);

    ExperimentConfig defaults;
    applyRulesPreset(RulesPreset::Project, defaults); // the project's best (docs/planners.md)
    setConfig(defaults);
    setEngineState(EngineState::Idle);
}

namespace {

// "sweep-policy" -> "sweepPolicy": a field's object name.
QString camelCase(const std::string& key) {
    QString out;
    bool upper = false;
    for (char ch : key) {
        if (ch == '-') {
            upper = true;
            continue;
        }
        out += upper ? QChar(ch).toUpper() : QChar(ch);
        upper = false;
    }
    return out;
}

} // namespace

void TrialControlsPanel::addPlannerField(QFormLayout* form, const PluginParameter& parameter) {
    PlannerField field{parameter, nullptr};
    const QString tip = QString::fromStdString(parameter.help);
    if (parameter.type == PluginParameter::Type::Choice) {
        auto* box = new QComboBox;
        for (const std::string& choice : parameter.choices) {
            QString text = QString::fromStdString(choice);
            if (choice == parameter.projectValue && choice != parameter.paperValue)
                text += tr(" (project)");
            if (choice == parameter.paperValue && choice != parameter.projectValue)
                text += tr(" (paper)");
            box->addItem(text, QString::fromStdString(choice));
        }
        connect(box, &QComboBox::currentIndexChanged, this, &TrialControlsPanel::updatePresetLabel);
        field.widget = box;
    } else if (parameter.type == PluginParameter::Type::Integer) {
        auto* box = intBox(static_cast<int>(parameter.min), static_cast<int>(parameter.max), tip);
        connect(box, &QSpinBox::valueChanged, this, &TrialControlsPanel::updatePresetLabel);
        field.widget = box;
    } else {
        auto* box =
            doubleBox(parameter.min, parameter.max, (parameter.max - parameter.min) / 100, 6, tip);
        connect(box, &QDoubleSpinBox::valueChanged, this, &TrialControlsPanel::updatePresetLabel);
        field.widget = box;
    }
    field.widget->setObjectName(camelCase(parameter.key));
    field.widget->setToolTip(tip);
    form->addRow(QString::fromStdString(parameter.key), field.widget);
    plannerFields_.push_back(field);
}

std::string TrialControlsPanel::fieldText(const PlannerField& field) {
    QString text;
    if (auto* box = qobject_cast<QComboBox*>(field.widget))
        text = box->currentData().toString();
    else if (auto* box = qobject_cast<QSpinBox*>(field.widget))
        text = QString::number(box->value());
    else
        text =
            QString::fromStdString(numberText(static_cast<QDoubleSpinBox*>(field.widget)->value()));
    return text.toStdString();
}

void TrialControlsPanel::setFieldText(const PlannerField& field, const std::string& text) {
    const QString value = QString::fromStdString(text);
    if (auto* box = qobject_cast<QComboBox*>(field.widget))
        box->setCurrentIndex(box->findData(value));
    else if (auto* box = qobject_cast<QSpinBox*>(field.widget))
        box->setValue(value.toInt());
    else
        static_cast<QDoubleSpinBox*>(field.widget)->setValue(value.toDouble());
}

void TrialControlsPanel::setMazeShape(int rows, int cols) {
    mazeRows_ = rows;
    mazeCols_ = cols;
    updateGamma();
}

void TrialControlsPanel::updateGamma() {
    gamma_->setEnabled(!autoGamma_->isChecked());
    if (autoGamma_->isChecked() && mazeRows_ > 0)
        gamma_->setValue(autoDiscount(mazeRows_, mazeCols_));
}

void TrialControlsPanel::applyPreset(int preset) {
    if (preset < 0) return; // Custom: the settings stay as they are
    ExperimentConfig c = config();
    applyRulesPreset(static_cast<RulesPreset>(preset), c);
    setConfig(c);
}

namespace {

bool sameRules(const ExperimentConfig& a, const ExperimentConfig& b) {
    const DynaParameters &p = a.params, &q = b.params;
    // With auto, the field shows the maze's value: only the choice of auto is compared.
    const bool sameGamma = p.autoGamma == q.autoGamma && (p.autoGamma || p.gamma == q.gamma);
    return p.planner == q.planner && p.alpha == q.alpha && p.beta == q.beta && sameGamma &&
           p.planningSteps == q.planningSteps && p.stepCost == q.stepCost &&
           p.policyLimit == q.policyLimit && p.revisitScale == q.revisitScale &&
           p.keepDeadEnds == q.keepDeadEnds && p.sharing == q.sharing &&
           p.markFreeOnReceipt == q.markFreeOnReceipt && p.plannerOptions == q.plannerOptions &&
           a.deadlock == b.deadlock && a.deadlockEvents == b.deadlockEvents &&
           a.freeSpace == b.freeSpace;
}

} // namespace

void TrialControlsPanel::updatePresetLabel() {
    const ExperimentConfig c = config();
    int match = -1;
    for (RulesPreset preset : {RulesPreset::Project, RulesPreset::Paper}) {
        ExperimentConfig p = c;
        applyRulesPreset(preset, p);
        if (sameRules(c, p)) match = int(preset);
    }
    const QSignalBlocker block(rules_); // a label, not a choice: nothing is applied
    rules_->setCurrentIndex(rules_->findData(match));
}

QString TrialControlsPanel::rulesPreset() const {
    return rules_->currentText();
}

void TrialControlsPanel::updateModeDependents() {
    // Only the cooperative mode has a team channel; classic and symmetric Dyna run one robot.
    const bool cooperative = mode_->currentData().toInt() == int(ExperimentMode::Cooperative);
    if (!cooperative && robots_->value() != 1) robots_->setValue(1);
    loss_->setEnabled(cooperative && parameters_->isEnabled());
    noise_->setEnabled(cooperative && parameters_->isEnabled());
    deadlock_->setEnabled(cooperative);
    // A planner's own parameters: the rows of the planner chosen.
    const PlannerInfo* planner = findPlanner(planner_->currentData().toString().toStdString());
    for (const PlannerField& field : plannerFields_) {
        const bool own = planner && findParameter(planner->parameters, field.parameter.key);
        plannerForm_->setRowVisible(field.widget, own);
        field.widget->setEnabled(own && parameters_->isEnabled());
    }
    // The rig has no Step (a real step is a drive) and runs at its own clock.
    const bool rig = runner() == Runner::Rig;
    speed_->setVisible(!rig);
    timeScale_->setVisible(rig && !rigRealTime_);
    step_->setVisible(!rig);
}

TrialControlsPanel::Runner TrialControlsPanel::runner() const {
    return static_cast<Runner>(runner_->currentData().toInt());
}

void TrialControlsPanel::setRunner(Runner runner) {
    runner_->setCurrentIndex(runner_->findData(int(runner)));
}

void TrialControlsPanel::setRigLabel(const QString& label) {
    runner_->setItemText(runner_->findData(int(Runner::Rig)), label);
}

void TrialControlsPanel::setRigRealTime(bool realTime) {
    rigRealTime_ = realTime;
    updateModeDependents();
}

double TrialControlsPanel::rigTimeScale() const {
    return timeScale_->value();
}

void TrialControlsPanel::setRigTimeScale(double scale) {
    timeScale_->setValue(scale);
}

ExperimentConfig TrialControlsPanel::config() const {
    ExperimentConfig c;
    c.mode = static_cast<ExperimentMode>(mode_->currentData().toInt());
    c.robots = robots_->value();
    c.trials = trials_->value();
    c.params.planner = planner_->currentData().toString().toStdString();
    c.params.alpha = alpha_->value();
    c.params.beta = beta_->value();
    c.params.gamma = gamma_->value(); // with auto: the effective value for the maze shown
    c.params.autoGamma = autoGamma_->isChecked();
    c.params.planningSteps = planning_->value();
    c.params.stepCost = stepCost_->value();
    c.loss = loss_->value();
    c.noise = noise_->value();
    c.deadlock = deadlock_->currentData().toString().toStdString();
    c.seed = static_cast<std::uint64_t>(seed_->value());
    c.maxSteps = maxSteps_->value();
    c.params.policyLimit = hidden_.params.policyLimit;
    c.params.revisitScale = hidden_.params.revisitScale;
    c.params.keepDeadEnds = hidden_.params.keepDeadEnds;
    c.params.sharing = hidden_.params.sharing;
    c.params.markFreeOnReceipt = hidden_.params.markFreeOnReceipt;
    c.params.plannerOptions = hidden_.params.plannerOptions;
    for (const PlannerField& field : plannerFields_)
        c.params.plannerOptions.set(field.parameter.key, fieldText(field));
    c.deadlockEvents = hidden_.deadlockEvents;
    c.freeSpace = hidden_.freeSpace;
    return c;
}

void TrialControlsPanel::setConfig(const ExperimentConfig& c) {
    hidden_ = c;
    const QSignalBlocker block(rules_);
    mode_->setCurrentIndex(mode_->findData(int(c.mode)));
    robots_->setValue(c.robots);
    trials_->setValue(c.trials);
    planner_->setCurrentIndex(planner_->findData(QString::fromStdString(c.params.planner)));
    for (const PlannerField& field : plannerFields_)
        setFieldText(field, optionText(c.params.plannerOptions, field.parameter));
    alpha_->setValue(c.params.alpha);
    beta_->setValue(c.params.beta);
    gamma_->setValue(c.params.gamma);
    autoGamma_->setChecked(c.params.autoGamma);
    updateGamma();
    planning_->setValue(c.params.planningSteps);
    stepCost_->setValue(c.params.stepCost);
    loss_->setValue(c.loss);
    noise_->setValue(c.noise);
    deadlock_->setCurrentIndex(deadlock_->findData(QString::fromStdString(c.deadlock)));
    seed_->setValue(static_cast<int>(std::min<std::uint64_t>(c.seed, 2147483647)));
    maxSteps_->setValue(c.maxSteps);
    updateModeDependents();
    updatePresetLabel();
}

double TrialControlsPanel::ticksPerSecond() const {
    return speed_->currentData().toDouble();
}

void TrialControlsPanel::setTicksPerSecond(double tps) {
    int best = 0;
    for (int i = 0; i < speed_->count(); ++i) {
        const double s = speed_->itemData(i).toDouble();
        if ((tps <= 0 && s <= 0) ||
            (tps > 0 && s > 0 &&
             std::abs(s - tps) < std::abs(speed_->itemData(best).toDouble() - tps)))
            best = i;
    }
    speed_->setCurrentIndex(best);
}

void TrialControlsPanel::setPlacementHeld(bool held) {
    acceptTracked_->setVisible(held);
    acceptTracked_->setEnabled(held);
}

void TrialControlsPanel::setEngineState(EngineState state, bool held) {
    const bool active = state == EngineState::Running || state == EngineState::Paused || held;
    parameters_->setEnabled(!active);
    runner_->setEnabled(!active);
    // Greyed, and saying why (a disabled widget still shows its tooltip).
    const QString locked = tr("Locked while a run is going: stop it (F8) to change this");
    parameters_->setToolTip(active ? locked : QString());
    runner_->setToolTip(active ? locked : tr("Where the trials run"));
    start_->setEnabled(state != EngineState::Running && !held);
    start_->setText(state == EngineState::Paused ? tr("Resume") : tr("Start"));
    pause_->setEnabled(state == EngineState::Running);
    step_->setEnabled(state != EngineState::Running && !held);
    stop_->setEnabled(active);
    release_->setVisible(held);
    release_->setEnabled(held);
    updateModeDependents();
}

} // namespace coopdyna
