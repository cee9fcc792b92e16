// The queue of prioritized sweeping (Moore & Atkeson 1993): states by expected |TD error|.
#pragma once

#include "grid/GridTypes.h"

#include <queue>
#include <utility>
#include <vector>

namespace coopdyna {

class SweepQueue {
public:
    SweepQueue() = default;
    explicit SweepQueue(int cellCount) : queued_(static_cast<std::size_t>(cellCount), 0.0f) {}

    // Queues state x with priority p, or raises its priority; a lower one than queued is ignored.
    void push(int x, float p) {
        float& q = queued_[x];
        if (p <= q) return;
        q = p;
        heap_.push({p, x});
    }

    bool empty() const { return heap_.empty(); }

    // The state with the highest priority; false when nothing is queued.
    bool pop(int& x) {
        while (!heap_.empty()) {
            const Entry e = heap_.top();
            heap_.pop();
            float& q = queued_[e.x];
            if (q != e.p) continue; // superseded by a higher push
            q = 0.0f;
            x = e.x;
            return true;
        }
        return false;
    }

    // The queued states and their priorities, by state. The order in which pop() takes them is a
    // function of these alone (ties by position), so pushing them into an empty queue restores it.
    std::vector<std::pair<int, float>> entries() const {
        std::vector<std::pair<int, float>> out;
        for (std::size_t x = 0; x < queued_.size(); ++x)
            if (queued_[x] > 0.0f) out.emplace_back(static_cast<int>(x), queued_[x]);
        return out;
    }
    int capacity() const { return static_cast<int>(queued_.size()); }

    void clear() {
        heap_ = {};
        std::fill(queued_.begin(), queued_.end(), 0.0f);
    }

private:
    struct Entry {
        float p;
        int x;
        bool operator<(const Entry& o) const {
            // Ties broken by position so the order never depends on the heap's internals.
            return p != o.p ? p < o.p : x > o.x;
        }
    };
    std::priority_queue<Entry> heap_;
    std::vector<float> queued_;
};

} // namespace coopdyna
