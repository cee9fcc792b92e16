// Latency probes for the fault tests: how long a thread was held by the program, net of the time the
// kernel kept it waiting for a CPU.
#pragma once

#include <QElapsedTimer>
#include <QTimer>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <sys/syscall.h>
#include <sys/types.h>
#include <unistd.h>

namespace coopdyna::testing {

// The calling thread's id, for threadRunQueueWaitNs().
inline pid_t currentThreadId() {
    return static_cast<pid_t>(::syscall(SYS_gettid));
}

// What the kernel has accounted for one thread: time on a CPU, and time runnable but waiting on a
// run queue (the CPU given to another task). /proc/self/task/TID/schedstat, fields 1 and 2.
struct ThreadSchedule {
    long long onCpuNs = 0;
    long long waitingNs = 0;
};

// nullopt where the kernel does not provide the accounting.
inline std::optional<ThreadSchedule> threadSchedule(pid_t tid) {
    const std::string path = "/proc/self/task/" + std::to_string(tid) + "/schedstat";
    std::FILE* f = std::fopen(path.c_str(), "r");
    if (!f) return std::nullopt;
    unsigned long long onCpu = 0, waiting = 0;
    const int n = std::fscanf(f, "%llu %llu", &onCpu, &waiting);
    std::fclose(f);
    if (n != 2) return std::nullopt;
    return ThreadSchedule{static_cast<long long>(onCpu), static_cast<long long>(waiting)};
}

inline std::optional<long long> threadRunQueueWaitNs(pid_t tid) {
    const auto s = threadSchedule(tid);
    return s ? std::optional<long long>(s->waitingNs) : std::nullopt;
}

// The id of this process's thread called `name` (QThread gives the native thread its objectName
// when it starts), or nullopt.
inline std::optional<pid_t> threadIdNamed(const std::string& name) {
    for (const auto& entry : std::filesystem::directory_iterator("/proc/self/task")) {
        std::ifstream comm(entry.path() / "comm");
        std::string line;
        if (std::getline(comm, line) && line == name)
            return static_cast<pid_t>(std::stol(entry.path().filename().string()));
    }
    return std::nullopt;
}

// The longest time the probe's thread (the UI thread of a test) did not run its event loop.
//
// A 5 ms precise timer ticks on the thread; every gap between two ticks is split into the time the
// thread spent waiting for a CPU (the kernel's run-queue accounting, read at each tick) and the
// rest: the time the thread was held, by its own work or by a blocking call. The limit
// ("the UI thread is never blocked for more than 50 ms") is on the held time: a loaded machine
// (2 cores, several builds) delays every thread, which is not the program blocking its UI, and the
// kernel measures exactly that delay for this very thread. Nothing is estimated and no margin is
// added; raw gaps are reported alongside. Where the kernel gives no run-queue figure the held time
// is the raw gap (the old, stricter test).
class EventLoopProbe {
public:
    EventLoopProbe() : tid_(currentThreadId()) {
        QObject::connect(&timer_, &QTimer::timeout, [this] { tick(); });
        timer_.setTimerType(Qt::PreciseTimer);
        clock_.start();
        last_ = threadSchedule(tid_);
        timer_.start(5);
        // What the thread is doing when it has not ticked for 40 ms: the kernel's view of its
        // current system call (/proc/self/task/TID/syscall and wchan), for the report.
        watchdog_ = std::jthread([this](std::stop_token stop) {
            while (!stop.stop_requested()) {
                std::this_thread::sleep_for(std::chrono::milliseconds(10));
                if (clock_.nsecsElapsed() - lastTickNs_.load() < 40'000'000) continue;
                std::ifstream sc("/proc/self/task/" + std::to_string(tid_) + "/syscall");
                std::ifstream wc("/proc/self/task/" + std::to_string(tid_) + "/wchan");
                std::string a, b;
                std::getline(sc, a);
                std::getline(wc, b);
                const std::lock_guard lock(stuckMutex_);
                stuck_ = "syscall " + a + ", wchan " + b;
            }
        });
    }
    std::string stuck() const {
        const std::lock_guard lock(stuckMutex_);
        return stuck_;
    }

    bool kernelAccounting() const { return last_.has_value(); }
    double maxGapMs() const { return maxGapNs_ / 1e6; }   // raw: wall time between two ticks
    double maxHeldMs() const { return maxHeldNs_ / 1e6; } // net of the run-queue wait in that gap
    double waitInMaxGapMs() const { return waitInMaxGapNs_ / 1e6; }
    double onCpuInMaxHeldMs() const { return onCpuInMaxHeldNs_ / 1e6; }
    double totalWaitMs() const { return totalWaitNs_ / 1e6; }
    long ticks() const { return ticks_; }
    std::string summary() const {
        std::ostringstream out;
        out << "UI probe: " << ticks_ << " ticks, longest held " << maxHeldMs() << " ms, longest raw gap "
            << maxGapMs() << " ms (of which " << waitInMaxGapMs() << " ms waiting for a CPU), "
            << totalWaitMs() << " ms waiting for a CPU in all; the longest held gap ran "
            << onCpuInMaxHeldMs() << " ms on a CPU; last seen stuck in: " << stuck()
            << (kernelAccounting() ? "" : " (no kernel run-queue accounting: held = raw)");
        return out.str();
    }

private:
    void tick() {
        const long long now = clock_.nsecsElapsed();
        const std::optional<ThreadSchedule> sched = threadSchedule(tid_);
        const long long gap = now - lastNs_;
        const bool both = sched && last_;
        const long long waited = both ? std::max(0LL, sched->waitingNs - last_->waitingNs) : 0;
        const long long onCpu = both ? std::max(0LL, sched->onCpuNs - last_->onCpuNs) : 0;
        const long long held = gap - waited;
        if (gap > maxGapNs_) {
            maxGapNs_ = gap;
            waitInMaxGapNs_ = waited;
        }
        if (held > maxHeldNs_) {
            maxHeldNs_ = held;
            onCpuInMaxHeldNs_ = onCpu;
        }
        totalWaitNs_ += waited;
        lastNs_ = now;
        lastTickNs_ = now;
        last_ = sched;
        ++ticks_;
    }

    pid_t tid_;
    QTimer timer_;
    QElapsedTimer clock_;
    long long lastNs_ = 0;
    std::optional<ThreadSchedule> last_;
    long long maxGapNs_ = 0, maxHeldNs_ = 0, waitInMaxGapNs_ = 0, totalWaitNs_ = 0, onCpuInMaxHeldNs_ = 0;
    long ticks_ = 0;
    std::atomic<long long> lastTickNs_{0};
    mutable std::mutex stuckMutex_;
    std::string stuck_;
    std::jthread watchdog_; // last member: stopped and joined first
};

// Median and maximum of a sample (sorted copy).
struct SampleStats {
    double median = 0, max = 0;
    static SampleStats of(std::vector<double> v) {
        if (v.empty()) return {};
        std::sort(v.begin(), v.end());
        return {v[v.size() / 2], v.back()};
    }
};

} // namespace coopdyna::testing
