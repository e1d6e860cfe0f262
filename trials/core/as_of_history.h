#pragma once

#include <cstddef>
#include <deque>
#include <utility>

#include "common/core/sim_time.h"

namespace usar::trials {

/// A value that changes at known sim times (an operator's counters after each decision), kept so
/// that it can be read as of an earlier time: the trial's end, when the process ran on for a tick
/// or two past it before it was stopped (a different number of ticks in each run). Keeps the
/// newest `keep` records; a time before the oldest one kept reads that oldest one.
template <class T>
class AsOfHistory {
 public:
  explicit AsOfHistory(T initial, std::size_t keep = 4096) : initial_(std::move(initial)), keep_(keep == 0 ? 1 : keep) {}

  /// The value from `at` on (times in non-decreasing order; a second record at the same time replaces the first).
  void record(SimTime at, const T& value) {
    if (!records_.empty() && records_.back().first == at)
      records_.back().second = value;
    else
      records_.emplace_back(at, value);
    if (records_.size() > keep_) {
      records_.pop_front();
      trimmed_ = true;
    }
  }
  /// The value recorded last at or before `t`: the initial value if nothing was recorded by then.
  const T& as_of(SimTime t) const {
    for (auto it = records_.rbegin(); it != records_.rend(); ++it)
      if (it->first <= t) return it->second;
    return trimmed_ && !records_.empty() ? records_.front().second : initial_;
  }
  /// The newest value (the initial one before any record).
  const T& latest() const { return records_.empty() ? initial_ : records_.back().second; }

 private:
  T initial_;
  std::size_t keep_;
  std::deque<std::pair<SimTime, T>> records_;
  bool trimmed_ = false;
};

}  // namespace usar::trials
