// Steps and deadlocks per trial, per robot, averaged over runs (the paper's Figure 4 measure).
#pragma once

#include "experiment/GridExecutor.h"

#include <map>
#include <vector>

namespace coopdyna {

struct TrialSummary {
    double meanSteps = 0;     // mean over runs of the trial's steps (mean of its legs, section 4)
    double meanDeadlocks = 0; // mean over runs of the deadlocks in the trial's legs
    double meanForced = 0;    // mean over runs of the forced steps in the trial's legs
    int runs = 0;             // how many runs completed at least one leg of this trial
};

// Memory stays bounded by robots x trials however many runs are added: each run's legs are folded
// into running sums once a leg of another run arrives (runs are added one after the other).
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
        long forced = 0;
    };
    struct Sums {
        double steps = 0;
        double deadlocks = 0;
        double forced = 0;
        int runs = 0;
    };
    using Key = std::pair<int, int>; // (robot, trial)
    static void fold(std::map<Key, Sums>& sums, const std::map<Key, TrialOfRun>& run);

    std::map<Key, Sums> folded_;
    std::map<Key, TrialOfRun> current_;
    int currentRun_ = 0;
};

} // namespace coopdyna
