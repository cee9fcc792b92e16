// How quickly a rig run's decisions follow its drives, and how much each robot planned per real
// step (coopdyna-cli run's report; docs/rig.md, "Planning that fills the drive time").
#pragma once

#include <vector>

namespace coopdyna::rig {

// How quickly the decisions follow the drives, in wall seconds, one entry per decision after the
// first (docs/rig.md, "Planning that fills the drive time"). A decision is due when the control
// cycle that sees the last drive of the tick arrive begins (when every robot stayed: when the
// decision that kept them returned); it is issued when decide() returns in the next cycle (a
// drive's first command goes out with that cycle's poses).
struct DecisionTiming {
    std::vector<double> dueToIssued; // includes the wait for the next control cycle
    // The supervisor's own work between the two moments: learning the steps, the K steps and
    // (auto) the planning in the cycle's spare time after them, copying the agents to the
    // planning shadows, the bounded wait for the planning thread to park, and deciding. Only
    // the wait and what runs past the next cycle's start can delay the decision.
    std::vector<double> work;
    std::vector<double> stopWait; // of `work`: waiting for the planning thread (at most the bound)
    std::vector<double> copy; // per planning interval started: copying the agents to the shadows
    // Planning intervals (`--planning auto`): started; swapped in at the decision; discarded
    // because the thread had not parked within the bound at the decision (or the live agents were
    // replaced meanwhile: a restore); and the hypothetical steps the discarded ones had made.
    long intervals = 0;
    long swapped = 0;
    long discarded = 0;
    long discardedSteps = 0;
    // Hypothetical steps each robot's learner got per real step, in step order: from the learning
    // of the step to the learning of the next (or, for a robot's last step, to the end of the
    // supervisor's planning after it). Fixed: K. Auto: the K and the rest made on the supervisor's
    // thread right after the learning, plus the planning thread's steps of the drive that
    // followed (swapped in); at most the cap.
    std::vector<std::vector<long>> stepsPerRealStep;
    // ... of which made right after the learning on the supervisor's thread (fixed: K, inside the
    // learning; auto: K plus what the control cycle's spare time allowed).
    std::vector<std::vector<long>> stepsAfterLearning;
};

} // namespace coopdyna::rig
