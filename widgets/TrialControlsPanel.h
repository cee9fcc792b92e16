// The trial controls: mode, team size, the Dyna parameters, channel and seed, speed, and the
// start / pause / step / stop / E-STOP buttons.
#pragma once

#include "TeamSnapshot.h"
#include "experiment/ExperimentConfig.h"
#include "plugins/PluginParameter.h"

#include <QWidget>
#include <string>
#include <vector>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QPushButton;
class QSpinBox;
class QGroupBox;

namespace coopdyna {

class TrialControlsPanel : public QWidget {
    Q_OBJECT
public:
    explicit TrialControlsPanel(QWidget* parent = nullptr);

    ExperimentConfig config() const;
    void setConfig(const ExperimentConfig& config);
    // Ticks per second; 0 means as fast as possible.
    double ticksPerSecond() const;
    void setTicksPerSecond(double tps);
    // `held`: a latched E-STOP holds the run (Release continues it, Stop ends it, Start waits).
    void setEngineState(EngineState state, bool held = false);
    // The maze's size, for the effective value of `γ auto` (1 - 1/(rows + cols), at least 0.9).
    void setMazeShape(int rows, int cols);

    QPushButton* emergencyStopButton() const { return estop_; }
    QPushButton* releaseButton() const { return release_; }
    QPushButton* startButton() const { return start_; }

    // The rules preset the settings match: "Project", "Paper (literal)" or "Custom" (the
    // combo's text; docs/paper-fidelity.md).
    QString rulesPreset() const;

    // What runs the trial: the closed-loop rig (simulated or hardware) or the fast grid executor.
    enum class Runner { Rig, Grid };
    Runner runner() const;
    void setRunner(Runner runner);
    // The label of the rig choice ("rig (simulated)" or "rig (hardware)").
    void setRigLabel(const QString& label);
    // Rig seconds per wall second on the simulated rig.
    double rigTimeScale() const;
    void setRigTimeScale(double scale);

signals:
    void startClicked();
    void pauseClicked();
    void stepClicked();
    void stopClicked();
    void emergencyStopClicked();
    void releaseClicked();
    void speedChanged(double ticksPerSecond);
    void robotsChanged(int robots);
    void runnerChanged(coopdyna::TrialControlsPanel::Runner runner);
    void rigTimeScaleChanged(double scale);

private:
    // A field for each planner parameter (PlannerRegistry); the chosen planner's are shown.
    struct PlannerField {
        PluginParameter parameter;
        QWidget* widget;
    };
    void updateModeDependents();
    void updateGamma();
    void applyPreset(int preset);
    void updatePresetLabel();
    void addPlannerField(QFormLayout* form, const PluginParameter& parameter);
    static std::string fieldText(const PlannerField& field);
    static void setFieldText(const PlannerField& field, const std::string& text);

    QGroupBox* parameters_;
    QComboBox* rules_;
    // The rules the panel has no field for (policy limit, revisit rule, dead ends, sharing,
    // marking on receipt, deadlock events, free space): the preset's or setConfig()'s.
    ExperimentConfig hidden_;
    QComboBox* mode_;
    QSpinBox* robots_;
    QSpinBox* trials_;
    QDoubleSpinBox* alpha_;
    QDoubleSpinBox* beta_;
    QDoubleSpinBox* gamma_;
    QCheckBox* autoGamma_;
    int mazeRows_ = 0;
    int mazeCols_ = 0;
    QSpinBox* planning_;
    QDoubleSpinBox* stepCost_;
    QDoubleSpinBox* loss_;
    QDoubleSpinBox* noise_;
    QComboBox* deadlock_;
    QSpinBox* seed_;
    QSpinBox* maxSteps_;
    QComboBox* speed_;
    QComboBox* planner_;
    std::vector<PlannerField> plannerFields_; // in plannerParameters() order
    QFormLayout* plannerForm_ = nullptr;
    QComboBox* runner_;
    QDoubleSpinBox* timeScale_;
    QPushButton* start_;
    QPushButton* pause_;
    QPushButton* step_;
    QPushButton* stop_;
    QPushButton* estop_;
    QPushButton* release_;
};

} // namespace coopdyna
