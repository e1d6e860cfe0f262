#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "common/core/sim_time.h"

namespace usar::lockstep {

/// The sim's barrier: which robots have answered the current tick. Tick k+1 may start once
/// every robot answered tick k (its velocity command for k arrived), or a timeout passed,
/// which the caller counts and reports.
class Barrier {
 public:
  explicit Barrier(std::size_t robots) : answered_(robots, false) {}

  /// Starts waiting for answers to tick `k`.
  void begin(Tick k) {
    tick_ = k;
    std::fill(answered_.begin(), answered_.end(), false);
    missing_ = answered_.size();
  }
  /// Records robot `i`'s answer to tick `k`; answers to other ticks are ignored.
  void answer(std::size_t i, Tick k) {
    if (k != tick_ || i >= answered_.size() || answered_[i]) return;
    answered_[i] = true;
    --missing_;
  }
  bool complete() const { return missing_ == 0; }
  std::size_t missing() const { return missing_; }
  bool answered(std::size_t i) const { return answered_[i]; }
  Tick tick() const { return tick_; }

 private:
  Tick tick_ = 0;
  std::vector<bool> answered_;
  std::size_t missing_ = 0;
};

}  // namespace usar::lockstep
