// Bounded hand-off from the receive thread to the pipeline worker: push never blocks, and when
// the queue is full the oldest item is dropped (newest wins) and counted.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>

namespace persontrack::daemon {

template <typename T>
class LatestQueue {
public:
    explicit LatestQueue(size_t capacity) : capacity_(capacity ? capacity : 1) {}

    // Returns false when an older item had to be dropped to make room.
    bool push(T item) {
        bool dropped = false;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            if (items_.size() >= capacity_) {
                items_.pop_front();
                ++dropped_;
                dropped = true;
            }
            items_.push_back(std::move(item));
        }
        cv_.notify_one();
        return !dropped;
    }

    // Waits up to timeout; false when nothing came (or the queue was closed and is empty).
    template <typename Rep, typename Period>
    bool pop(T& out, std::chrono::duration<Rep, Period> timeout) {
        std::unique_lock<std::mutex> lock(mutex_);
        if (!cv_.wait_for(lock, timeout, [&] { return !items_.empty() || closed_; })) return false;
        if (items_.empty()) return false;
        out = std::move(items_.front());
        items_.pop_front();
        return true;
    }

    void close() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            closed_ = true;
        }
        cv_.notify_all();
    }

    uint64_t dropped() const {
        std::lock_guard<std::mutex> lock(mutex_);
        return dropped_;
    }
    size_t size() const {
        std::lock_guard<std::mutex> lock(mutex_);
        return items_.size();
    }

private:
    size_t capacity_;
    mutable std::mutex mutex_;
    std::condition_variable cv_;
    std::deque<T> items_;
    uint64_t dropped_ = 0;
    bool closed_ = false;
};

}  // namespace persontrack::daemon
