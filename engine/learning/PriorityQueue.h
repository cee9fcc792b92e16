// The queue of prioritized sweeping (Moore & Atkeson 1993): states by priority, each at most once.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace coopdyna {

// An indexed binary max-heap over the states 0..n-1: a state is in the heap at most once, so the
// heap is bounded by the state count and never allocates after construction; push (insert or
// raise) and pop are O(log n). Ties are broken by the smaller state index, so the order never
// depends on the history of the heap.
class SweepQueue {
public:
    SweepQueue() = default;
    explicit SweepQueue(int cellCount)
        : position_(static_cast<std::size_t>(cellCount), -1),
          priority_(static_cast<std::size_t>(cellCount), 0.0f) {
        heap_.reserve(static_cast<std::size_t>(cellCount));
    }
    // A copy keeps the reserve of the heap (a plain vector copy would hold only the queued
    // states), so a copy's push() never allocates either; an assignment into a queue of the same
    // capacity reuses its buffers (the rig's planning shadows, docs/planners.md).
    SweepQueue(const SweepQueue& o) : position_(o.position_), priority_(o.priority_) {
        heap_.reserve(o.position_.size());
        heap_ = o.heap_;
    }
    SweepQueue& operator=(const SweepQueue& o) {
        if (this == &o) return *this;
        heap_.reserve(o.position_.size());
        heap_ = o.heap_;
        position_ = o.position_;
        priority_ = o.priority_;
        return *this;
    }
    SweepQueue(SweepQueue&&) noexcept = default;
    SweepQueue& operator=(SweepQueue&&) noexcept = default;
    ~SweepQueue() = default;

    int capacity() const { return static_cast<int>(position_.size()); }
    int size() const { return static_cast<int>(heap_.size()); }
    bool empty() const { return heap_.empty(); }
    bool contains(int x) const { return position_[x] >= 0; }
    float priority(int x) const { return position_[x] >= 0 ? priority_[x] : 0.0f; }

    // Queues state x with priority p, or raises its priority; a priority no higher than the queued
    // one changes nothing.
    void push(int x, float p) {
        int i = position_[x];
        if (i >= 0) {
            if (p <= priority_[x]) return;
        } else {
            i = static_cast<int>(heap_.size());
            heap_.push_back(x); // within the reserved capacity: no allocation
            position_[x] = i;
        }
        priority_[x] = p;
        siftUp(i);
    }

    // Takes the state with the highest priority; false when nothing is queued.
    bool pop(int& x) {
        if (heap_.empty()) return false;
        x = heap_.front();
        position_[x] = -1;
        const int last = heap_.back();
        heap_.pop_back();
        if (!heap_.empty()) {
            heap_.front() = last;
            position_[last] = 0;
            siftDown(0);
        }
        return true;
    }

    // The queued states, in heap order (a checkpoint writes them with their priorities; the pop
    // order depends only on that set, not on the heap's layout).
    const std::vector<int>& queued() const { return heap_; }

    void clear() {
        for (int x : heap_)
            position_[x] = -1;
        heap_.clear();
    }

private:
    bool above(int a, int b) const { // state a before state b
        return priority_[a] != priority_[b] ? priority_[a] > priority_[b] : a < b;
    }
    void place(int i, int x) {
        heap_[i] = x;
        position_[x] = i;
    }
    void siftUp(int i) {
        const int x = heap_[i];
        while (i > 0) {
            const int parent = (i - 1) / 2;
            if (!above(x, heap_[parent])) break;
            place(i, heap_[parent]);
            i = parent;
        }
        place(i, x);
    }
    void siftDown(int i) {
        const int x = heap_[i];
        const int n = static_cast<int>(heap_.size());
        for (;;) {
            int child = 2 * i + 1;
            if (child >= n) break;
            if (child + 1 < n && above(heap_[child + 1], heap_[child])) ++child;
            if (!above(heap_[child], x)) break;
            place(i, heap_[child]);
            i = child;
        }
        place(i, x);
    }

    std::vector<int> heap_;     // states, heap-ordered by priority_
    std::vector<int> position_; // index in heap_, or -1 when not queued
    std::vector<float> priority_;
};

} // namespace coopdyna
