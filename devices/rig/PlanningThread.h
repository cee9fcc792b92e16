// The rig's planning thread (`--planning auto`): plans the team's robots in turn between two
// decisions, on what its owner gave it (the planning shadows), until it is asked to stop.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace coopdyna::rig {

class PlanningThread {
public:
    // `plan(r, stop, maxSteps)`: at most maxSteps hypothetical steps of robot r, returning early
    // once `stop` is set; returns how many it did. Called on this thread only, and only between
    // start() and the moment the thread parks (parked() true again).
    using PlanFunction = std::function<long(int robot, const std::atomic<bool>& stop, long max)>;
    // Steps one robot plans before the next robot's turn (round robin: each robot gets its share).
    static constexpr long kSliceSteps = 1024;

    PlanningThread(int robots, PlanFunction plan);
    // Stops and joins: waits for a plan function that is running to return.
    ~PlanningThread();
    PlanningThread(const PlanningThread&) = delete;
    PlanningThread& operator=(const PlanningThread&) = delete;

    // One planning interval: plans robot r until it has done budget[r] steps in this interval (0:
    // not at all), or until stop. Only when parked (returns false and does nothing while the
    // thread still runs an earlier interval); resets the counts first. Returns at once.
    bool start(const std::vector<long>& budget);
    // Asks the thread to stop and waits at most `bound` (spinning, never sleeping) for it to
    // park. True if it has parked: then nothing runs the plan function until the next start(),
    // and planned() may be read. False: the thread is still inside the plan function (for
    // instance descheduled); it parks as soon as it runs again and sees the flag.
    bool stopWithin(std::chrono::nanoseconds bound);
    // The same without a bound: waits until the thread has parked (the tests; the destructor).
    void stop();
    // The thread has parked: it has finished its interval (stopped, or every open robot at the
    // cap) and touches nothing of its owner's until the next start().
    bool parked() const { return !requested_.load(std::memory_order_acquire); }
    bool planning() const { return !parked(); }

    // Steps robot r planned in the current (or last) interval; read only when parked().
    long planned(int r) const { return planned_[static_cast<std::size_t>(r)]; }
    // Wall seconds the thread has spent planning, and how many stops found it planning; read
    // only when parked().
    double busySeconds() const;
    long interruptions() const { return interruptions_; }

private:
    void loop();

    PlanFunction plan_;
    std::vector<long> planned_;
    std::vector<long> budget_;
    std::atomic<bool> stop_{false};
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    // start() asked for planning; false again once the thread has parked (stored under the mutex
    // with release order after its last write of planned_; readers need no lock).
    std::atomic<bool> requested_{false};
    bool quit_ = false;
    double busySeconds_ = 0;
    long interruptions_ = 0;
    std::thread thread_; // last: it starts once everything above is built
};

} // namespace coopdyna::rig
