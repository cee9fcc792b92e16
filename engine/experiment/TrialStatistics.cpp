#include "experiment/TrialStatistics.h"

#include <algorithm>

namespace coopdyna {

void TrialStatistics::fold(std::map<Key, Sums>& sums, const std::map<Key, TrialOfRun>& run) {
    for (const auto& [key, t] : run) {
        Sums& s = sums[key];
        s.steps += static_cast<double>(t.steps) / t.legs;
        s.deadlocks += static_cast<double>(t.deadlocks);
        s.forced += static_cast<double>(t.forced);
        ++s.runs;
    }
}

void TrialStatistics::add(const LegRecord& leg) {
    if (leg.run != currentRun_) {
        fold(folded_, current_);
        current_.clear();
        currentRun_ = leg.run;
    }
    TrialOfRun& t = current_[{leg.robot, leg.trial}];
    t.steps += leg.steps;
    t.deadlocks += leg.deadlocks;
    t.forced += leg.forced;
    ++t.legs;
}

TrialSummary TrialStatistics::summary(int robot, int trial) const {
    std::map<Key, Sums> sums;
    if (auto it = folded_.find({robot, trial}); it != folded_.end()) sums[it->first] = it->second;
    if (auto it = current_.find({robot, trial}); it != current_.end())
        fold(sums, {{it->first, it->second}});
    TrialSummary s;
    const auto it = sums.find({robot, trial});
    if (it == sums.end() || it->second.runs == 0) return s;
    s.runs = it->second.runs;
    s.meanSteps = it->second.steps / s.runs;
    s.meanDeadlocks = it->second.deadlocks / s.runs;
    s.meanForced = it->second.forced / s.runs;
    return s;
}

int TrialStatistics::robots() const {
    int n = 0;
    for (const auto& [key, v] : folded_)
        n = std::max(n, key.first);
    for (const auto& [key, v] : current_)
        n = std::max(n, key.first);
    return n;
}

int TrialStatistics::trials() const {
    int n = 0;
    for (const auto& [key, v] : folded_)
        n = std::max(n, key.second);
    for (const auto& [key, v] : current_)
        n = std::max(n, key.second);
    return n;
}

} // namespace coopdyna
