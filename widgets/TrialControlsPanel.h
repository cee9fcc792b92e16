// The trial controls: mode, team size, the Dyna parameters, channel and seed, speed, and the
// start / pause / step / stop / E-STOP buttons.
#pragma once

#include "TeamSnapshot.h"
#include "experiment/ExperimentConfig.h"

#include <QWidget>

class QComboBox;
class QDoubleSpinBox;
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
    void setEngineState(EngineState state);

    QPushButton* emergencyStopButton() const { return estop_; }

signals:
    void startClicked();
    void pauseClicked();
    void stepClicked();
    void stopClicked();
    void emergencyStopClicked();
    void speedChanged(double ticksPerSecond);
    void robotsChanged(int robots);

private:
    void updateModeDependents();

    QGroupBox* parameters_;
    QComboBox* mode_;
    QSpinBox* robots_;
    QSpinBox* trials_;
    QDoubleSpinBox* alpha_;
    QDoubleSpinBox* beta_;
    QDoubleSpinBox* gamma_;
    QSpinBox* planning_;
    QDoubleSpinBox* stepCost_;
    QDoubleSpinBox* loss_;
    QDoubleSpinBox* noise_;
    QComboBox* deadlock_;
    QSpinBox* seed_;
    QSpinBox* maxSteps_;
    QComboBox* speed_;
    QPushButton* start_;
    QPushButton* pause_;
    QPushButton* step_;
    QPushButton* stop_;
    QPushButton* estop_;
};

} // namespace coopdyna
