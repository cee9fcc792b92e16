#include "experiment/TrialStatistics.h"

#include <algorithm>

namespace coopdyna {

void TrialStatistics::add(const LegRecord& leg) {
    TrialOfRun& t = trials_[{leg.robot, leg.trial}][leg.run];
    t.steps += leg.steps;
    t.deadlocks += leg.deadlocks;
    ++t.legs;
}

TrialSummary TrialStatistics::summary(int robot, int trial) const {
    TrialSummary s;
    const auto it = trials_.find({robot, trial});
    if (it == trials_.end()) return s;
    for (const auto& [run, t] : it->second) {
        s.meanSteps += static_cast<double>(t.steps) / t.legs;
        s.meanDeadlocks += static_cast<double>(t.deadlocks);
        ++s.runs;
    }
    s.meanSteps /= s.runs;
    s.meanDeadlocks /= s.runs;
    return s;
}

int TrialStatistics::robots() const {
    int n = 0;
    for (const auto& [key, runs] : trials_) n = std::max(n, key.first);
    return n;
}

int TrialStatistics::trials() const {
    int n = 0;
    for (const auto& [key, runs] : trials_) n = std::max(n, key.second);
    return n;
}

} // namespace coopdyna
