#include "rig/PlanningThread.h"

#include <algorithm>
#include <chrono>

namespace coopdyna::rig {

PlanningThread::PlanningThread(int robots, PlanFunction plan)
    : plan_(std::move(plan)), planned_(static_cast<std::size_t>(robots), 0),
      open_(static_cast<std::size_t>(robots), 0), thread_([this] { loop(); }) {}

PlanningThread::~PlanningThread() {
    stop_.store(true, std::memory_order_release);
    {
        std::lock_guard lock(mutex_);
        quit_ = true;
    }
    wake_.notify_all();
    thread_.join();
}

void PlanningThread::start(const std::vector<char>& open, long cap) {
    stop();
    bool work = false; // the thread is stopped: planned_ is ours to read
    for (std::size_t r = 0; r < planned_.size() && r < open.size(); ++r)
        work = work || (open[r] && planned_[r] < cap);
    if (!work) return; // every robot has its cap for this interval: no need to wake the thread
    {
        std::lock_guard lock(mutex_);
        open_.assign(planned_.size(), 0);
        std::copy_n(open.begin(), std::min(open.size(), open_.size()), open_.begin());
        cap_ = cap;
        stop_.store(false, std::memory_order_release);
        requested_.store(true, std::memory_order_release);
    }
    wake_.notify_all();
}

// The thread notices the flag within one chunk of steps (microseconds); sleeping on the condition
// at once would add the scheduler's wake-up (tens of microseconds) to the decision, so the caller
// first spins a little.
void PlanningThread::stop() {
    if (!requested_.load(std::memory_order_acquire)) return;
    stop_.store(true, std::memory_order_release);
    for (int spin = 0; spin < 20000 && requested_.load(std::memory_order_acquire); ++spin)
        if (spin > 200) std::this_thread::yield();
    std::unique_lock lock(mutex_);
    if (requested_.load(std::memory_order_acquire)) {
        wake_.wait(lock, [this] { return !requested_.load(std::memory_order_acquire); });
    }
    ++interruptions_;
}

bool PlanningThread::planning() const {
    return requested_.load(std::memory_order_acquire);
}

void PlanningThread::resetCounts() {
    std::lock_guard lock(mutex_); // the thread is stopped: this only orders the writes
    std::fill(planned_.begin(), planned_.end(), 0);
}

double PlanningThread::busySeconds() const {
    std::lock_guard lock(mutex_);
    return busySeconds_;
}

// Parked until start(); then round robin over the open robots, kSliceSteps at a time, until the
// stop flag or every open robot has reached the cap (a prioritized robot whose queue is empty
// plans nothing: it is done too). Parks again and tells stop() so.
void PlanningThread::loop() {
    std::unique_lock lock(mutex_);
    for (;;) {
        wake_.wait(lock, [this] { return quit_ || requested_.load(std::memory_order_acquire); });
        if (quit_) return;
        const long cap = cap_;
        const std::vector<char> open = open_; // once per start(), not per step
        lock.unlock();
        const auto began = std::chrono::steady_clock::now();
        bool more = true;
        while (more && !stop_.load(std::memory_order_acquire)) {
            more = false;
            for (std::size_t r = 0; r < planned_.size(); ++r) {
                if (stop_.load(std::memory_order_acquire)) break;
                if (!open[r] || planned_[r] >= cap) continue;
                const long n =
                    plan_(static_cast<int>(r), stop_, std::min(kSliceSteps, cap - planned_[r]));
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
