// The newest-frame hand-over between a capture thread and its consumer: stale frames are
// overwritten, never queued.
#pragma once

#include "vision/FrameSource.h"

#include <mutex>
#include <optional>

namespace coopdyna {

// The producer overwrites an untaken frame; the consumer takes whatever is newest.
class LatestFrameSlot {
public:
    LatestFrameSlot() = default;
    LatestFrameSlot(const LatestFrameSlot&) = delete;
    LatestFrameSlot& operator=(const LatestFrameSlot&) = delete;
    // The last owner may be another thread than the last producer, joined through Qt (whose
    // thread join ThreadSanitizer cannot see): the frame is released under the lock, so the
    // producer's last put() visibly happens before it.
    ~LatestFrameSlot() {
        const std::lock_guard lock(mutex_);
        frame_.reset();
    }
    // Returns true if the slot was empty, i.e. the consumer must be told that a frame is waiting.
    bool put(VideoFrame frame) {
        const std::lock_guard lock(mutex_);
        const bool wasEmpty = !frame_.has_value();
        if (!wasEmpty) ++dropped_;
        frame_ = std::move(frame);
        return wasEmpty;
    }
    std::optional<VideoFrame> take() {
        const std::lock_guard lock(mutex_);
        std::optional<VideoFrame> out = std::move(frame_);
        frame_.reset();
        return out;
    }
    bool pending() const {
        const std::lock_guard lock(mutex_);
        return frame_.has_value();
    }
    qint64 dropped() const {
        const std::lock_guard lock(mutex_);
        return dropped_;
    }

private:
    mutable std::mutex mutex_;
    std::optional<VideoFrame> frame_;
    qint64 dropped_ = 0;
};

} // namespace coopdyna
