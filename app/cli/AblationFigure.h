// The ablation of the project's rules against the paper's (docs/paper-fidelity.md): per arena and
// rule variant the first trip, trial 5 with 95 % intervals and the capped legs, from a sweep CSV of
// studies/ablation.json (`coopdyna-cli figure ablation`), and the deadlock-rule study's table and
// figure from the same kind of CSV (`figure deadlock-rules`).
#pragma once

#include <QString>
#include <QStringList>
#include <string>
#include <vector>

namespace coopdyna::cli {

struct Estimate {
    double mean = 0;
    double half = 0; // half-width of the 95 % interval (t, over runs)
    int runs = 0;    // runs that contribute
};

struct AblationCell {
    std::string arena;   // the first part of the variant label ("Dyna maze (1 robot)")
    std::string variant; // the rest ("project - step cost")
    Estimate firstTrip;  // trial 1's forward leg, per run the mean over robots
    Estimate trial5;     // trial 5 (mean of its legs), per run the mean over the robots that had it
    Estimate total;      // per run: the steps of every leg of every robot
    Estimate deadlocks;  // per run: the deadlock events of every leg of every robot
    Estimate lastTrial;  // the last trial of the sweep, as trial5
    int lastTrialNumber = 0;
    int cappedLegs = 0; // legs that reached max_steps (counted with max_steps steps)
    int legs = 0;
    int maxSteps = 0;
};

// Reads sweep CSVs with a `variant` column "ARENA / RULES"; throws BadInput naming FILE:LINE.
std::vector<AblationCell> readAblation(const QStringList& csvFiles);

// The table (Markdown) and the figure: one chart per arena, first trip and trial 5 (log steps,
// with their 95 % intervals dotted) against the rule variant (numbered as in the table).
std::string ablationTable(const std::vector<AblationCell>& cells);
void renderAblationFigure(const std::vector<AblationCell>& cells, const QString& out);

// The deadlock-rule study (studies/deadlock-rules.json, docs/team-rules.md): variants "ARENA /
// RULE"; per arena each rule's total steps per run, its last trial, deadlock events and capped
// legs, and its total as a multiple of the total of the arena's variant whose label starts with
// `reference` (the paper's random rule). `figure deadlock-rules`.
std::string deadlockRulesTable(const std::vector<AblationCell>& cells,
                               const std::string& reference);
void renderDeadlockRulesFigure(const std::vector<AblationCell>& cells, const std::string& reference,
                               const QString& out);

} // namespace coopdyna::cli
