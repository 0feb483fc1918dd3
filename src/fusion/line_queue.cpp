// The one queue between the input threads and the fusion loop.
#include <chrono>

#include "persontrack/fusion/inputs.h"

namespace persontrack::fusion {

double steady_now_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

void LineQueue::push(InLine line) {
    {
        std::lock_guard<std::mutex> lock(mu_);
        if (q_.size() >= max_) {
            dropped_.fetch_add(1);
            return;
        }
        q_.push_back(std::move(line));
    }
    cv_.notify_one();
}

void LineQueue::wake() {
    {
        std::lock_guard<std::mutex> lock(mu_);
        woken_ = true;
    }
    cv_.notify_one();
}

std::vector<InLine> LineQueue::take(double timeout_s) {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                 [&] { return !q_.empty() || woken_; });
    woken_ = false;
    std::vector<InLine> out(std::make_move_iterator(q_.begin()), std::make_move_iterator(q_.end()));
    q_.clear();
    return out;
}

}  // namespace persontrack::fusion
