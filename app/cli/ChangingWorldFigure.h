// `coopdyna-cli figure blocking|shortcut`: Sutton & Barto's Figures 8.4 and 8.5 (cumulative reward
// against time steps in a maze that changes), for Dyna-Q, Dyna-Q+ and Dyna-PI with and without
// its exploration bonus.
#pragma once

#include "experiment/ExperimentConfig.h"
#include "grid/Maze.h"

#include <QString>
#include <cstdint>
#include <string>
#include <vector>

namespace coopdyna::cli {

// One of the book's experiments (section 8.3): the maze before and after, when it changes, the
// step budget, the planning steps n and Dyna-Q+'s kappa.
struct BookExperiment {
    std::string name; // "blocking" or "shortcut"
    Maze before, after;
    long change = 0;
    long budget = 0;
    int planningSteps = 0;
    double kappa = 0;
};

// The experiment by name (the mazes from the built-in resources); throws BadInput for another.
BookExperiment bookExperiment(const QString& name);

// The book's setting for one method: one robot, classic Dyna (back to the start at the goal),
// epsilon-greedy 0.1, alpha 1, gamma 0.95, reward 1 at the goal and nothing else, the experiment's
// n and change and budget. `method`: q (Dyna-Q), q-plus (Dyna-Q+ with kappa), pi (Dyna-PI: its
// own alpha 4 and beta 0.1, the book's gamma and reward), pi-bonus (Dyna-PI with pi-bonus kappa).
// `qModel`: the Q planners' q-model (map or tried).
ExperimentConfig bookConfig(const BookExperiment& e, const std::string& method,
                            const std::string& qModel, int runs, std::uint64_t seed);

// The mean cumulative reward over the runs at every step 0..budget.
std::vector<double> cumulativeReward(const BookExperiment& e, const ExperimentConfig& config);

// Renders the figure to `out` and returns the table it prints: each method's mean cumulative
// reward at a third, two thirds and the end of the budget. `referenceDir` (may be empty): the
// curves of studies/book-dyna-reference.py --curves, drawn dashed.
std::string renderBookFigure(const BookExperiment& e, int runs, std::uint64_t seed,
                             const std::string& qModel, const QString& referenceDir,
                             const QString& out);

} // namespace coopdyna::cli
