// A replayed team as the views show it: the snapshot of a run rebuilt at a recorded decision
// (replay/RunReplay.h), with the headings of the decision's moves and, on the rig, the tracked
// poses recorded last before it.
#pragma once

#include "TeamSnapshot.h"
#include "replay/RunReplay.h"

#include <optional>
#include <vector>

namespace coopdyna {

// The poses of the last pose record before decision record k + 1 of `run` ("=": as in the one
// before); empty for a grid run.
std::vector<std::optional<GroundPose>> recordedPosesAt(const replay::RecordingIndex& index,
                                                       const replay::RunIndex& run, long k);

// `replay` stands at decision record k (RunReplay::seek(k)). `headings` carries each robot's last
// heading from one call to the next (the direction of its last move).
TeamSnapshot replaySnapshot(const replay::RunReplay& replay, const replay::RecordingIndex& index,
                            const replay::RunIndex& run, long k, std::vector<double>& headings);

// Of `runLegs` (the run's rows of legs.csv, in order), those that had ended when `team` was
// replayed: per robot as many of its rows as its trial and leg say it had finished (symmetric
// modes two a trial, dyna one), all of them once it is done.
std::vector<LegRecord> legsEndedAt(const TeamSnapshot& team, const std::vector<LegRecord>& runLegs,
                                   bool symmetric);

} // namespace coopdyna
