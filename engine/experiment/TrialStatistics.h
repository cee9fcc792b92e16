// Steps and deadlocks per trial, per robot, averaged over runs (the paper's Figure 4 measure).
#pragma once

#include "experiment/GridExecutor.h"

#include <map>
#include <vector>

namespace coopdyna {

struct TrialSummary {
    double meanSteps = 0;     // mean over runs of the trial's steps (mean of its legs, section 4)
    double meanDeadlocks = 0; // mean over runs of the deadlocks in the trial's legs
    int runs = 0;             // how many runs completed at least one leg of this trial
};

class TrialStatistics {
public:
    void add(const LegRecord& leg);
    // summary(robot, trial), both 1-based; runs == 0 if nothing was recorded.
    TrialSummary summary(int robot, int trial) const;
    int robots() const;
    int trials() const;

private:
    struct TrialOfRun {
        long steps = 0;
        int legs = 0;
        long deadlocks = 0;
    };
    // (robot, trial) -> run -> legs of that trial
    std::map<std::pair<int, int>, std::map<int, TrialOfRun>> trials_;
};

} // namespace coopdyna
