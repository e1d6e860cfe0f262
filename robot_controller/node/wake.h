#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>

namespace usar::controller {

/// What wakes the control thread: Fast DDS's listener threads only notify() (a flag write under
/// a lock held for nothing longer), the control thread waits and then takes every sample itself.
class Wake {
 public:
  /// Called from any thread: data arrived (or a deadline or liveliness changed).
  void notify() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ready_ = true;
    }
    cv_.notify_one();
  }
  /// Waits until notified or stopped, at most `timeout`, and clears the notification.
  void wait(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, timeout, [this] { return ready_ || stopping_.load(); });
    ready_ = false;
  }
  /// Called from any thread: the loop ends.
  void stop() {
    stopping_.store(true);
    cv_.notify_all();
  }
  bool stopping() const { return stopping_.load(); }
  const std::atomic<bool>& stopping_flag() const { return stopping_; }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool ready_ = false;
  std::atomic<bool> stopping_{false};
};

}  // namespace usar::controller
