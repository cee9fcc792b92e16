#include "rig/PlanningThread.h"

#include <algorithm>

namespace coopdyna::rig {

PlanningThread::PlanningThread(int robots, PlanFunction plan)
    : plan_(std::move(plan)), planned_(static_cast<std::size_t>(robots), 0),
      budget_(static_cast<std::size_t>(robots), 0), thread_([this] { loop(); }) {}

PlanningThread::~PlanningThread() {
    stop_.store(true, std::memory_order_release);
    {
        std::lock_guard lock(mutex_);
        quit_ = true;
    }
    wake_.notify_all();
    thread_.join();
}

bool PlanningThread::start(const std::vector<long>& budget) {
    if (!parked()) return false;
    // Parked: planned_ and the rest are ours until requested_ is set again.
    std::fill(planned_.begin(), planned_.end(), 0);
    bool work = false;
    for (std::size_t r = 0; r < planned_.size() && r < budget.size(); ++r)
        work = work || budget[r] > 0;
    if (!work) return true; // nothing to plan in this interval: no need to wake the thread
    {
        std::lock_guard lock(mutex_);
        std::fill(budget_.begin(), budget_.end(), 0);
        std::copy_n(budget.begin(), std::min(budget.size(), budget_.size()), budget_.begin());
        stop_.store(false, std::memory_order_release);
        requested_.store(true, std::memory_order_release);
    }
    wake_.notify_all();
    return true;
}

// The thread notices the flag within one DynaAgent::kStopCheckSteps chunk (microseconds) when it
// runs; the caller spins for at most `bound` and then goes on without it. No sleep, no lock: a
// descheduled planning thread costs the caller the bound, never more.
bool PlanningThread::stopWithin(std::chrono::nanoseconds bound) {
    if (parked()) return true;
    stop_.store(true, std::memory_order_release);
    ++interruptions_;
    const auto until = std::chrono::steady_clock::now() + bound;
    while (!parked())
        if (std::chrono::steady_clock::now() >= until) return false;
    return true;
}

void PlanningThread::stop() {
    if (stopWithin(std::chrono::microseconds(200))) return;
    std::unique_lock lock(mutex_);
    wake_.wait(lock, [this] { return parked(); });
}

double PlanningThread::busySeconds() const {
    std::lock_guard lock(mutex_);
    return busySeconds_;
}

// Parked until start(); then round robin over the robots with a budget, kSliceSteps at a time,
// until the stop flag or every robot has done its budget (a prioritized robot whose queue is
// empty plans nothing: it is done too). Parks again and tells stop() so.
void PlanningThread::loop() {
    std::unique_lock lock(mutex_);
    for (;;) {
        wake_.wait(lock, [this] { return quit_ || requested_.load(std::memory_order_acquire); });
        if (quit_) return;
        const std::vector<long> budget = budget_; // once per start(), not per step
        lock.unlock();
        const auto began = std::chrono::steady_clock::now();
        bool more = true;
        while (more && !stop_.load(std::memory_order_acquire)) {
            more = false;
            for (std::size_t r = 0; r < planned_.size(); ++r) {
                if (stop_.load(std::memory_order_acquire)) break;
                if (planned_[r] >= budget[r]) continue;
                const long n = plan_(static_cast<int>(r), stop_,
                                     std::min(kSliceSteps, budget[r] - planned_[r]));
                planned_[r] += n;
                if (n > 0) more = true;
            }
        }
        const double busy =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
        lock.lock();
        busySeconds_ += busy;
        requested_.store(false, std::memory_order_release);
        wake_.notify_all();
    }
}

} // namespace coopdyna::rig
