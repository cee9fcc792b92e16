// `coopdyna-cli figure 1|4|5|study`: the paper's figures (and the larger-world study's charts) as
// PNG files, painted offscreen with the widgets' ArenaPainter and Qt Charts.
#pragma once

#include "experiment/ExperimentConfig.h"
#include "experiment/TrialStatistics.h"
#include "grid/Maze.h"
#include "learning/DynaAgent.h"
#include "learning/PolicyTable.h"

#include <QImage>
#include <QSize>
#include <QStringList>
#include <QTransform>
#include <cstdint>
#include <memory>
#include <vector>

class QCoreApplication;

namespace coopdyna::cli {

int runFigureCommand(const QStringList& args);

// The application object for a run of coopdyna-cli whose subcommand is `figure`: a QApplication
// (Qt Charts needs one) on the offscreen platform unless QT_QPA_PLATFORM says otherwise.
std::unique_ptr<QCoreApplication> makeFigureApplication(int& argc, char** argv);

// A robot's learner at the moment it first entered the goal, with its goal-directed policy.
struct FirstGoalEntry {
    DynaAgent agent; // its state right after that step (policy already transformed, §2.2)
    // The policy just before the transformation: the agent's table transformed back.
    PolicyTable goalDirected;
    // The cells the agent's transformation left as they are (DynaParameters::keepDeadEnds).
    std::vector<char> deadEnds;
    long ticks = 0; // ticks the executor ran until then
};

// Runs `config` (run 1) on `maze` until robot `robot` (1-based) first ends a forward leg; throws
// std::runtime_error if it never does within config.maxSteps.
FirstGoalEntry firstGoalEntry(const Maze& maze, const ExperimentConfig& config, int robot);

// The dead ends the agent's transformation treats like obstacles (docs/learning-rules.md):
// transforming with them again undoes the agent's transformation.
std::vector<char> transformDeadEnds(const DynaAgent& agent);

// Figure 1's setting: one symmetric robot with the paper's parameters (section 4).
ExperimentConfig figure1Config(std::uint64_t seed);

// Mean steps and deadlocks per trial over `config.runs` runs (the measure of Figure 4, section 4).
TrialStatistics runTrials(const Maze& maze, const ExperimentConfig& config);

// One panel: the maze and a policy's arrows (largest value; none where all <= 0, Figure 1), drawn
// into an image of `size`. `mapping` receives the ground -> pixel transform used.
QImage renderPolicyPanel(const Maze& maze, const PolicyTable& policy, QSize size,
                         QTransform* mapping = nullptr);

} // namespace coopdyna::cli
