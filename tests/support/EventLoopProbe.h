// Event-loop latency probes for the fault and GUI tests: how long a thread was held by the program,
// net of the time the kernel kept it waiting for a CPU.
#pragma once

#include <QElapsedTimer>
#include <QEventLoop>
#include <QTimer>
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <sys/syscall.h>
#include <sys/types.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace coopdyna::testing {

// The limit: the UI thread is never blocked for more than 50 ms. Sanitizer builds
// (COOPDYNA_SANITIZE) run the UI thread's own work 2-5x slower, so there the limit is 150 ms: they
// look for memory and thread errors, the default build holds the 50 ms.
#if defined(__SANITIZE_THREAD__)
// ThreadSanitizer slows every instrumented access 5-15x (a UI pass held 315 ms in CI): there the
// probe only reports, the limit is a hang detector.
inline constexpr double kUiHeldLimitMs = 2000.0;
#elif defined(COOPDYNA_SANITIZER_BUILD)
inline constexpr double kUiHeldLimitMs = 150.0;
#else
inline constexpr double kUiHeldLimitMs = 50.0;
#endif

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

// Runs this thread's event loop until `done()` holds (checked every millisecond) or `ms` pass.
// Unlike QTest::qWaitFor, which sleeps 10 ms between passes, the thread only ever waits in the
// event loop: the probe below can tell that wait (idle) from a blocking call.
inline bool waitInEventLoop(const std::function<bool()>& done, int ms) {
    if (done()) return true;
    QEventLoop loop;
    QTimer check;
    QElapsedTimer clock;
    clock.start();
    bool ok = false;
    QObject::connect(&check, &QTimer::timeout, &loop, [&] {
        if (done()) ok = true;
        if (ok || clock.elapsed() >= ms) loop.quit();
    });
    check.start(1);
    loop.exec();
    return ok;
}

inline void waitMs(int ms) {
    static_cast<void>(waitInEventLoop([] { return false; }, ms));
}

// The longest time the probe's thread (the UI thread of a test) was held: kept from its event loop
// by its own work or a blocking call.
//
// A 5 ms precise timer ticks on the thread. Each gap between two ticks is split with the kernel's
// accounting of this very thread (/proc/self/task/TID/schedstat): time on a CPU, time runnable but
// waiting for a CPU, and the rest, asleep. While a gap grows past 20 ms a watchdog thread samples
// every 5 ms what the thread is in (/proc/self/task/TID/syscall). Asleep time counts as held
// unless every sample of it saw the thread idle in the event loop's wait (poll/ppoll/epoll):
// then the tick came late because the thread was not woken in time (a loaded or paused virtual
// CPU), not because anything held it. So held = on-CPU + asleep in anything but the event loop.
// The limit ("the UI thread is never blocked for more than 50 ms") is on that; the raw
// gaps and what they were made of are reported. Where the kernel gives no accounting the held
// time is the raw gap (the old, stricter test).
class EventLoopProbe {
public:
    EventLoopProbe() : tid_(currentThreadId()) {
        QObject::connect(&timer_, &QTimer::timeout, [this] { tick(); });
        timer_.setTimerType(Qt::PreciseTimer);
        clock_.start();
        last_ = threadSchedule(tid_);
        timer_.start(5);
        watchdog_ = std::jthread([this](std::stop_token stop) { watch(stop); });
    }

    bool kernelAccounting() const { return last_.has_value(); }
    // Forgets the maxima (the next phase of a test is measured on its own).
    void reset() {
        maxGapNs_ = maxHeldNs_ = 0;
        gapWhat_.clear();
        heldWhat_.clear();
    }
    double maxGapMs() const { return maxGapNs_ / 1e6; } // raw: wall time between two ticks
    double maxHeldMs() const {
        return maxHeldNs_ / 1e6;
    } // on a CPU + asleep outside the event loop
    long ticks() const { return ticks_; }
    std::string summary() const {
        std::ostringstream out;
        out << "UI probe: " << ticks_ << " ticks, longest held " << maxHeldMs() << " ms ("
            << heldWhat_ << "); longest raw gap " << maxGapMs() << " ms (" << gapWhat_ << "); "
            << totalWaitNs_ / 1e6 << " ms waiting for a CPU in all"
            << (kernelAccounting() ? "" : " (no kernel accounting: held = raw)");
        return out.str();
    }

private:
    static bool idleWait(const std::string& syscall) {
        // x86-64: poll 7, select 23, epoll_wait 232, pselect6 270, ppoll 271, epoll_pwait 281.
        static const std::set<std::string> idle{"7", "23", "232", "270", "271", "281"};
        return idle.count(syscall) > 0;
    }

    void watch(const std::stop_token& stop) {
        const std::string path = "/proc/self/task/" + std::to_string(tid_) + "/syscall";
        while (!stop.stop_requested()) {
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
            const long long since = lastTickNs_.load();
            if (clock_.nsecsElapsed() - since < 20'000'000) continue;
            std::ifstream in(path);
            std::string first;
            in >> first; // the syscall number, "running", or -1 (blocked outside a syscall)
            const std::lock_guard lock(samplesMutex_);
            if (samplesGap_ != since) {
                samplesGap_ = since;
                samples_.clear();
            }
            samples_.push_back(first);
        }
    }

    void tick() {
        const long long now = clock_.nsecsElapsed();
        const std::optional<ThreadSchedule> sched = threadSchedule(tid_);
        const long long gap = now - lastNs_;
        const bool both = sched && last_;
        const long long waited = both ? std::max(0LL, sched->waitingNs - last_->waitingNs) : 0;
        const long long onCpu = both ? std::max(0LL, sched->onCpuNs - last_->onCpuNs) : gap;
        const long long asleep = std::max(0LL, gap - waited - onCpu);
        std::vector<std::string> seen;
        {
            const std::lock_guard lock(samplesMutex_);
            if (samplesGap_ == lastNs_) seen = samples_;
        }
        long sleeping = 0, idle = 0;
        for (const std::string& s : seen)
            if (s != "running") {
                ++sleeping;
                if (idleWait(s)) ++idle;
            }
        // Idle only if the thread was seen asleep and only ever in the event loop's wait.
        const bool asleepIdle = both && sleeping > 0 && idle == sleeping;
        const long long held = both ? onCpu + (asleepIdle ? 0 : asleep) : gap;
        std::ostringstream what;
        what << onCpu / 1e6 << " ms on a CPU, " << waited / 1e6 << " ms waiting for one, "
             << asleep / 1e6 << " ms asleep" << (asleepIdle ? " in the event loop" : "")
             << "; syscalls seen:";
        for (const std::string& s : seen)
            what << ' ' << s;
        if (gap > maxGapNs_) {
            maxGapNs_ = gap;
            gapWhat_ = what.str();
        }
        if (held > maxHeldNs_) {
            maxHeldNs_ = held;
            heldWhat_ = what.str();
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
    long long maxGapNs_ = 0, maxHeldNs_ = 0, totalWaitNs_ = 0;
    std::string gapWhat_, heldWhat_;
    long ticks_ = 0;
    std::atomic<long long> lastTickNs_{0};
    std::mutex samplesMutex_;
    long long samplesGap_ = -1; // the tick time the samples belong to (the gap after it)
    std::vector<std::string> samples_;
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
