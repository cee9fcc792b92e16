// `--planning auto` on the simulated rig: the planning thread fills the time between decisions,
// each decision has at least K hypothetical steps and at most the cap, and planning never holds a
// decision up.
#include "files/MazeFile.h"
#include "rig/PlanningThread.h"
#include "rig/RigTrialSupervisor.h"
#include "rig/SimulatedRig.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <gtest/gtest.h>
#include <mutex>
#include <numeric>
#include <thread>

using namespace coopdyna;
using namespace coopdyna::rig;

namespace {

Maze autoPlanningMaze(const char* name) {
    const MazeLoad load = loadMazeFile(QString(COOPDYNA_MAZE_DIR) + "/" + name);
    if (!load.maze) throw std::runtime_error(load.error);
    return *load.maze;
}

ExperimentConfig autoPlanningConfig(int robots, int trials, int k, long cap) {
    ExperimentConfig c;
    c.mode = robots > 1 ? ExperimentMode::Cooperative : ExperimentMode::Symmetric;
    c.robots = robots;
    c.trials = trials;
    c.params.planningSteps = k;
    c.planning = PlanningMode::Auto;
    c.planningCap = cap;
    c.seed = 3;
    return c;
}

// The simulated rig's closed loop, one control cycle at each pose update (as SimulatedRigLoop),
// with what the app does after a cycle: a snapshot's read of every agent's tables (the thread
// plans on the shadows meanwhile), then resumePlanning(). `waitForCap`: before the next cycle the
// test waits until the planning thread has stopped by itself (every robot has reached the cap): a
// rig with time to spare. Otherwise the cycles follow each other at once (the planning thread
// gets whatever time is left). `afterCycle`: the test's own step after each cycle.
struct AutoLoopResult {
    bool finished = false;
    std::vector<int> realSteps; // per robot, over its legs
    long evaluationsRead = 0;   // values read that planning had set
};

AutoLoopResult runAutoLoop(const Maze& maze, RigTrialSupervisor& supervisor, bool waitForCap,
                           double maxSeconds = 3600,
                           const std::function<void()>& afterCycle = nullptr) {
    SimulatedRig rig(maze, supervisor.homes(), {});
    AutoLoopResult result;
    result.realSteps.assign(supervisor.homes().size(), 0);
    supervisor.onLegEnded = [&](const LegRecord& l) {
        result.realSteps[static_cast<std::size_t>(l.robot - 1)] += l.steps;
    };
    const double period = 1.0 / rig.settings().trackingRate;
    double nextControl = rig.time();
    while (!supervisor.finished() && rig.time() < maxSeconds) {
        if (rig.time() + 1e-9 >= nextControl) {
            nextControl += period;
            if (waitForCap)
                while (supervisor.planningNow())
                    std::this_thread::yield();
            rig.setCommands(
                supervisor.update(rig.time(), rig.poseSource().poses(rig.time()), rig.linkUp()));
            for (const RobotRun& robot : supervisor.robots()) // a snapshot, while it plans on
                for (float v : robot.agent.evaluation(robot.agent.leg()))
                    result.evaluationsRead += v != 0.0f ? 1 : 0; // reads what planning writes
            supervisor.resumePlanning();
            if (afterCycle) afterCycle();
        }
        rig.step();
    }
    result.finished = supervisor.finished();
    return result;
}

// A gate the test closes on the planning thread: standing for a scheduler that has descheduled
// it for as long as the test likes. Each wait has a generous failsafe so a broken build fails
// instead of hanging.
class PlanningLatch {
public:
    void close() {
        std::lock_guard lock(mutex_);
        closed_ = true;
    }
    void open() {
        {
            std::lock_guard lock(mutex_);
            closed_ = false;
        }
        changed_.notify_all();
    }
    // On the planning thread: blocks while closed.
    void pass() {
        std::unique_lock lock(mutex_);
        if (!closed_) return;
        ++held_;
        changed_.notify_all();
        changed_.wait(lock, [this] { return !closed_; });
        --held_;
    }
    bool waitUntilHeld() {
        std::unique_lock lock(mutex_);
        return changed_.wait_for(lock, std::chrono::seconds(60), [this] { return held_ > 0; });
    }
    bool held() const {
        std::lock_guard lock(mutex_);
        return held_ > 0;
    }

private:
    mutable std::mutex mutex_;
    std::condition_variable changed_;
    bool closed_ = false;
    int held_ = 0;
};

} // namespace

// Cycles back to back, a cap far beyond what a cycle's gap allows: the run ends (a planning that
// did not stop when a decision came due would hold update() for 10^9 steps), every real step of
// every robot had at least K = 40 hypothetical steps, and one count per real step was kept.
TEST(RigAutoPlanning, EveryDecisionHasAtLeastKStepsAndPlanningStopsWhenItIsDue) {
    const Maze maze = autoPlanningMaze("paper-two-robots.maze");
    RigTrialSupervisor supervisor(maze, autoPlanningConfig(2, 1, 40, 1000000000L), {}, 1);
    ASSERT_TRUE(supervisor.autoPlanning());
    const AutoLoopResult result = runAutoLoop(maze, supervisor, false);
    ASSERT_TRUE(result.finished);
    EXPECT_GT(result.evaluationsRead, 0);
    const DecisionTiming& timing = supervisor.decisionTiming();
    ASSERT_EQ(timing.stepsPerRealStep.size(), 2u);
    for (std::size_t r = 0; r < 2; ++r) {
        const auto& steps = timing.stepsPerRealStep[r];
        const auto& after = timing.stepsAfterLearning[r];
        EXPECT_EQ(static_cast<int>(steps.size()), result.realSteps[r]) << "robot " << r + 1;
        ASSERT_EQ(after.size(), steps.size());
        for (std::size_t i = 0; i < steps.size(); ++i) {
            ASSERT_GE(after[i], 40) << "robot " << r + 1; // K right after each learning
            ASSERT_GE(steps[i], after[i]) << "robot " << r + 1;
        }
        EXPECT_GT(supervisor.planningRate(static_cast<int>(r)), 0);
    }
    EXPECT_EQ(timing.dueToIssued.size(), timing.work.size());
    EXPECT_GT(timing.dueToIssued.size(), 10u);
}

// With time to spare between the cycles each robot plans exactly the cap for each real step: K
// and whatever the cycle's spare time allowed after the learning on the supervisor's thread, the
// rest on the planning thread (a robot's last step has no drive after it: only the first part).
// No control period is set here, so the first part is K.
TEST(RigAutoPlanning, WithTimeToSpareEachRobotPlansTheCapPerRealStep) {
    const Maze maze = autoPlanningMaze("paper-two-robots.maze");
    RigTrialSupervisor supervisor(maze, autoPlanningConfig(2, 1, 100, 3000), {}, 1);
    const AutoLoopResult result = runAutoLoop(maze, supervisor, true);
    ASSERT_TRUE(result.finished);
    for (std::size_t r = 0; r < 2; ++r) {
        const auto& steps = supervisor.decisionTiming().stepsPerRealStep[r];
        const auto& after = supervisor.decisionTiming().stepsAfterLearning[r];
        ASSERT_EQ(static_cast<int>(steps.size()), result.realSteps[r]);
        ASSERT_EQ(after.size(), steps.size());
        for (std::size_t i = 0; i + 1 < steps.size(); ++i) {
            ASSERT_EQ(steps[i], 3000) << "robot " << r + 1 << ", step " << i;
            ASSERT_GE(after[i], 100) << "robot " << r + 1 << ", step " << i;
            ASSERT_LE(after[i], 3000) << "robot " << r + 1 << ", step " << i;
        }
        EXPECT_EQ(steps.back(), after.back()) << "robot " << r + 1;
        EXPECT_GE(steps.back(), 100);
    }
}

// The decision is issued one control cycle after the learning, so the supervisor's thread plans
// the robots that learned for up to half the control period it was told (the loop's rate) — and
// only then: without a period every real step gets exactly K there. The cap still holds for the
// whole window of a real step. The cycles here follow each other at once, the thread given no
// time to spare, so what a step gets beyond K after its learning is the supervisor's.
TEST(RigAutoPlanning, AfterTheLearningTheSupervisorPlansInTheControlPeriodsSpareTime) {
    const Maze maze = autoPlanningMaze("paper-two-robots.maze");
    const auto afterLearning = [&](std::chrono::nanoseconds period, long cap) {
        RigTrialSupervisor supervisor(maze, autoPlanningConfig(2, 1, 40, cap), {}, 1);
        supervisor.setControlPeriod(period);
        EXPECT_EQ(supervisor.controlPeriod(), period);
        const AutoLoopResult result = runAutoLoop(maze, supervisor, false);
        EXPECT_TRUE(result.finished);
        return supervisor.decisionTiming();
    };
    const DecisionTiming none = afterLearning(std::chrono::nanoseconds(0), 1000000000L);
    for (std::size_t r = 0; r < 2; ++r) {
        ASSERT_FALSE(none.stepsAfterLearning[r].empty());
        for (long n : none.stepsAfterLearning[r])
            ASSERT_EQ(n, 40) << "robot " << r + 1;
    }
    const DecisionTiming spare = afterLearning(std::chrono::milliseconds(4), 1000000000L);
    for (std::size_t r = 0; r < 2; ++r) {
        const auto& after = spare.stepsAfterLearning[r];
        const auto more = std::count_if(after.begin(), after.end(), [](long n) { return n > 40; });
        EXPECT_GE(more * 4, static_cast<long>(after.size())) << "robot " << r + 1;
        for (long n : after)
            ASSERT_GE(n, 40);
    }
    const DecisionTiming capped = afterLearning(std::chrono::milliseconds(4), 200);
    for (std::size_t r = 0; r < 2; ++r)
        for (std::size_t i = 0; i < capped.stepsPerRealStep[r].size(); ++i) {
            ASSERT_LE(capped.stepsPerRealStep[r][i], 200) << "robot " << r + 1;
            ASSERT_LE(capped.stepsAfterLearning[r][i], 200) << "robot " << r + 1;
            ASSERT_GE(capped.stepsAfterLearning[r][i], 40) << "robot " << r + 1;
        }
}

// An auto run learns: one robot with K = 0 (auto plans up to the cap between decisions) needs
// fewer real steps over its trials than the same seed without planning.
TEST(RigAutoPlanning, AnAutoRunNeedsFewerStepsThanNoPlanningOnTheSameSeed) {
    const Maze maze = autoPlanningMaze("paper-two-robots.maze");
    ExperimentConfig none = autoPlanningConfig(1, 3, 0, 1);
    none.planning = PlanningMode::Fixed;
    RigTrialSupervisor without(maze, none, {}, 1);
    RigTrialSupervisor with(maze, autoPlanningConfig(1, 3, 0, 2000), {}, 1);
    ASSERT_FALSE(without.autoPlanning());
    const AutoLoopResult a = runAutoLoop(maze, without, false, 36000);
    const AutoLoopResult b = runAutoLoop(maze, with, true, 36000);
    ASSERT_TRUE(a.finished);
    ASSERT_TRUE(b.finished);
    EXPECT_LT(b.realSteps[0], a.realSteps[0]);
    EXPECT_LT(b.realSteps[0] * 2, a.realSteps[0])
        << "auto " << b.realSteps[0] << ", K = 0 " << a.realSteps[0];
}

// The thread's bounded stop: while the plan function is held, stopWithin(0) returns false at once
// and start() refuses a new interval; once released the thread sees the flag and parks.
TEST(PlanningThread, StopWithinDoesNotWaitForAHeldPlanFunction) {
    PlanningLatch latch;
    latch.close();
    std::atomic<long> calls{0};
    PlanningThread thread(1, [&](int, const std::atomic<bool>&, long max) {
        ++calls;
        latch.pass();
        return max;
    });
    ASSERT_TRUE(thread.parked());
    ASSERT_TRUE(thread.start({1000000}));
    ASSERT_TRUE(latch.waitUntilHeld());
    EXPECT_FALSE(thread.stopWithin(std::chrono::nanoseconds(0)));
    EXPECT_FALSE(thread.stopWithin(std::chrono::microseconds(200)));
    EXPECT_FALSE(thread.parked());
    EXPECT_FALSE(thread.start({1000000})); // still inside the earlier interval
    EXPECT_TRUE(latch.held());
    latch.open();
    thread.stop(); // waits: the thread runs again, sees the flag after this slice and parks
    EXPECT_TRUE(thread.parked());
    EXPECT_EQ(calls.load(), 1);
    EXPECT_EQ(thread.planned(0), PlanningThread::kSliceSteps);
    EXPECT_TRUE(thread.stopWithin(std::chrono::nanoseconds(0)));
    ASSERT_TRUE(thread.start({10})); // a new interval, counted from 0
    thread.stop();
    EXPECT_LE(thread.planned(0), 10);
}

// "No decision delayed by planning": with the planning thread held inside its plan function (a
// descheduled thread, for as long as the test likes) the decisions go on: update() returns, the
// robots drive, and every real step learned meanwhile got only what the supervisor's thread makes
// after the learning (K, and more if the cycle has spare time), i.e. nothing of the held
// interval's shadows reached the live agents.
// Released, the thread parks, its interval counts as discarded with the steps it had made, and
// planning resumes: later intervals are swapped in again, and the run ends.
TEST(RigAutoPlanning, DecisionsGoOnWhileThePlanningThreadIsHeldAndItsWorkIsDropped) {
    const Maze maze = autoPlanningMaze("paper-two-robots.maze");
    PlanningLatch latch; // outlives the supervisor, whose thread may wait in it
    RigTrialSupervisor supervisor(maze, autoPlanningConfig(2, 3, 40, 5000), {}, 1);
    struct OpenAtExit {
        PlanningLatch& latch;
        ~OpenAtExit() { latch.open(); } // before the supervisor joins its thread
    } openAtExit{latch};
    // Robot 1's slices pass the gate: robot 0 has planned in the interval the thread is held in.
    supervisor.shadowPlanner()->setGate([&](int r) {
        if (r == 1) latch.pass();
    });
    const DecisionTiming& timing = supervisor.decisionTiming();
    enum class Phase { Before, Closing, Held, After } phase = Phase::Before;
    std::size_t heldFrom[2] = {0, 0}, heldTo[2] = {0, 0};
    long swappedWhenHeld = 0, swappedAtRelease = 0, mark = 0, decisionsWhileHeld = 0;
    bool heldThroughout = true;
    const auto decisions = [&] { return static_cast<long>(timing.dueToIssued.size()); };
    const AutoLoopResult result = runAutoLoop(maze, supervisor, false, 3600, [&] {
        switch (phase) {
        case Phase::Before:
            if (decisions() >= 5) {
                latch.close(); // the thread stops at robot 1's next slice, whenever that is
                phase = Phase::Closing;
            }
            break;
        case Phase::Closing:
            if (latch.held()) { // the thread is inside the plan function, held
                phase = Phase::Held;
                mark = decisions();
                swappedWhenHeld = timing.swapped;
                for (std::size_t r = 0; r < 2; ++r)
                    heldFrom[r] = timing.stepsPerRealStep[r].size();
            }
            break;
        case Phase::Held:
            heldThroughout = heldThroughout && latch.held();
            if (decisions() >= mark + 20) {
                decisionsWhileHeld = decisions() - mark;
                swappedAtRelease = timing.swapped;
                for (std::size_t r = 0; r < 2; ++r)
                    heldTo[r] = timing.stepsPerRealStep[r].size();
                latch.open();
                phase = Phase::After;
            }
            break;
        case Phase::After:
            break;
        }
    });
    ASSERT_TRUE(result.finished);
    ASSERT_EQ(phase, Phase::After);
    EXPECT_TRUE(heldThroughout);
    EXPECT_GE(decisionsWhileHeld, 20);
    EXPECT_EQ(swappedAtRelease, swappedWhenHeld); // nothing swapped in while the thread was held
    for (std::size_t r = 0; r < 2; ++r) {
        const auto& steps = timing.stepsPerRealStep[r];
        const auto& after = timing.stepsAfterLearning[r];
        ASSERT_GE(heldTo[r], heldFrom[r] + 19) << "robot " << r + 1;
        // Conservatively from the second real step recorded in the hold: its window lay wholly
        // within it, and all it got is what the supervisor's thread made after the learning.
        for (std::size_t i = heldFrom[r] + 1; i < heldTo[r]; ++i) {
            EXPECT_EQ(steps[i], after[i]) << "robot " << r + 1 << ", step " << i;
            EXPECT_GE(after[i], 40) << "robot " << r + 1 << ", step " << i;
        }
        for (long n : steps)
            EXPECT_GE(n, 40);
    }
    EXPECT_GE(timing.discarded, 1);
    EXPECT_GT(timing.discardedSteps, 0);         // robot 0 had planned before the gate
    EXPECT_GT(timing.swapped, swappedAtRelease); // planning came back after the release
    EXPECT_LE(timing.swapped + timing.discarded, timing.intervals);
    EXPECT_GE(timing.swapped + timing.discarded + 1, timing.intervals);
}
