// The rig's planning between decisions (`--planning auto`): each robot's planning shadow (a copy
// of its learner with its own random stream), the planning thread that plans on the shadows while
// the robots drive, and each interval's end: swapped in at the decision, or discarded.
#pragma once

#include "experiment/ExperimentConfig.h"
#include "experiment/GridExecutor.h"
#include "learning/DynaAgent.h"
#include "random/Random.h"
#include "rig/RigDecisionTiming.h"

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace coopdyna::rig {

class PlanningThread;

// One per RigTrialSupervisor with auto planning. It reads and swaps the team's agents only on the
// supervisor's thread; the planning thread touches only the shadows (docs/planners.md, "The
// shadow"). The timing's interval counts (intervals, swapped, discarded, copy) are its own.
class RigShadowPlanner {
public:
    // How long a decision may wait for the planning thread to park before it discards the
    // interval.
    static constexpr std::chrono::microseconds kSwapBound{200};

    RigShadowPlanner(GridExecutor& team, const ExperimentConfig& config, int run,
                     DecisionTiming& timing);
    ~RigShadowPlanner(); // the planning thread stops and joins first
    RigShadowPlanner(const RigShadowPlanner&) = delete;
    RigShadowPlanner& operator=(const RigShadowPlanner&) = delete;

    // Starts the next interval if none runs and the thread has parked (never waits: a thread not
    // parked yet is tried again at the next cycle). Each robot may plan what the cap leaves it.
    void resume();
    // The decision is due: the running interval is swapped in if the thread parks within the
    // bound, else dropped; the steps planned since the last decision are then forgotten.
    void closeAtDecision();
    // The live agents are about to be written (a restore, a test's or relocation's change): the
    // running interval is discarded; `forgetPlanned` also forgets the steps swapped in since the
    // last decision (a restore: another history).
    void drop(bool forgetPlanned);
    // Robot r planned `steps` on the live learner after its learning, beyond K (the supervisor's
    // thread): the thread's budget for the drive shrinks by as much.
    void plannedAfterLearning(std::size_t r, long steps) { plannedSinceDue_[r] += steps; }

    bool planning() const; // the thread is planning now
    // The shadows' random streams (while an interval runs, as it began): a recording's checkpoint.
    std::vector<std::string> streams() const;
    // A discarded interval's steps are still unknown (the thread has not parked since).
    bool discardPending() const { return lastDiscarded_; }
    // Seconds the decisions have waited for the thread since the last resetStopWait().
    double stopWait() const { return stopWait_; }
    void resetStopWait() { stopWait_ = 0; }

    // A test's seam: called on the planning thread before each slice of robot r's planning (a
    // test holds the thread there, as a scheduler that deschedules it would). Set before the
    // first interval.
    void setGate(std::function<void(int robot)> gate) { gate_ = std::move(gate); }

private:
    // Ends the running interval: swaps the shadows in if `swap` and the thread parks within the
    // bound, else discards it. Returns whether it swapped.
    bool endInterval(bool swap);

    struct Shadow {
        DynaAgent agent;
        Random rng;
    };
    GridExecutor& team_;
    DecisionTiming& timing_;
    std::vector<Shadow> shadows_;        // never resized after construction
    std::vector<Random> streamsAtStart_; // the shadows' streams as the running interval began
    std::vector<char> open_;             // the robots planned in the running interval
    std::vector<long> budget_;           // ... and their steps still allowed by the cap
    // Steps planned after the learning beyond K since the last decision (the thread's budget is
    // the cap less them).
    std::vector<long> plannedSinceDue_;
    bool intervalOpen_ = false;  // the shadows were copied from the live agents and given out
    bool lastDiscarded_ = false; // the thread's counts of the last interval were not swapped
    double stopWait_ = 0;
    std::function<void(int)> gate_;
    std::unique_ptr<PlanningThread> thread_; // last: it uses the above
};

} // namespace coopdyna::rig
