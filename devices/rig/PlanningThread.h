// The rig's planning thread (`--planning auto`): plans the team's robots in turn between two
// decisions until the supervisor stops it, so the drive time is spent planning.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace coopdyna::rig {

class PlanningThread {
public:
    // `plan(r, stop, maxSteps)`: at most maxSteps hypothetical steps of robot r, returning early
    // once `stop` is set; returns how many it did (GridExecutor::plan). Called on this thread
    // only, and only between start() and the return of stop().
    using PlanFunction = std::function<long(int robot, const std::atomic<bool>& stop, long max)>;
    // Steps one robot plans before the next robot's turn (round robin: each robot gets its share).
    static constexpr long kSliceSteps = 1024;

    PlanningThread(int robots, PlanFunction plan);
    ~PlanningThread(); // stops and joins
    PlanningThread(const PlanningThread&) = delete;
    PlanningThread& operator=(const PlanningThread&) = delete;

    // Plans robot r (for every r with open[r]) until it has done `cap` steps since resetCounts(),
    // or until stop(). Returns at once; a running planning is stopped first. Wakes the thread only
    // if some open robot is below the cap.
    void start(const std::vector<char>& open, long cap);
    // Sets the stop flag and waits until the thread plans no more: it returns within one
    // DynaAgent::kStopCheckSteps chunk of one robot. Then, and until the next start(), nothing on
    // the planning thread touches the team. Cheap when the thread is idle.
    void stop();
    bool planning() const;

    // Steps robot r planned on this thread since resetCounts(); call while stopped.
    long planned(int r) const { return planned_[static_cast<std::size_t>(r)]; }
    void resetCounts();
    // Wall seconds the thread has spent planning, and how many times stop() found it planning.
    double busySeconds() const;
    long interruptions() const { return interruptions_; }

private:
    void loop();

    PlanFunction plan_;
    std::vector<long> planned_;
    std::vector<char> open_;
    long cap_ = 0;
    std::atomic<bool> stop_{false};
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    // start() asked for planning; false again once the thread has parked (written under the
    // mutex; stop() may read it without, spinning briefly before it sleeps on the condition).
    std::atomic<bool> requested_{false};
    bool quit_ = false;
    double busySeconds_ = 0;
    long interruptions_ = 0;
    std::thread thread_; // last: it starts once everything above is built
};

} // namespace coopdyna::rig
