#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

#include "common/core/sim_time.h"

namespace usar::bridge {

/// The sim's clock as the bridge last heard it (rt/usar/clock). Thread-safe; its lock is a leaf
/// (taken by no one holding it, and it calls nothing), so any class may read it under its own.
class SimClock {
 public:
  struct Now {
    SimTime time;
    Tick tick = 0;
  };

  /// A clock sample arrived (a DDS thread): wakes wait().
  void set(SimTime time, Tick tick);
  /// The newest sample (zero before any).
  Now now() const;
  /// The newest sample's time in ns (>= 0), without the lock: WebSocket timestamps.
  std::uint64_t ts() const { return static_cast<std::uint64_t>(std::max<std::int64_t>(0, ns_.load())); }
  /// Waits until a sample arrives or `timeout` passes; returns the newest sample's time.
  SimTime wait(std::chrono::milliseconds timeout);

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  Now now_;
  std::atomic<std::int64_t> ns_{0};
};

}  // namespace usar::bridge
