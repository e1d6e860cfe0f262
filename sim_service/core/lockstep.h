#pragma once

#include <algorithm>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "common/core/sim_time.h"

namespace usar::sim {

/// Lockstep bookkeeping: which robots have answered the current tick.
/// Tick k+1 may start once every robot answered tick k (or a timeout passed,
/// which the caller counts and reports).
class LockstepBarrier {
 public:
  explicit LockstepBarrier(std::size_t robots) : answered_(robots, false) {}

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

/// Lockstep with operators (sim.clock.lockstep_operators): at each of their decision ticks
/// (every `every` ticks from 0) the next tick waits until `operators` participants have
/// reported that tick ready (LockstepReady_): they saw it, acted, and had their commands answered.
class OperatorGate {
 public:
  OperatorGate(int operators, int every) : operators_(operators), every_(every < 1 ? 1 : every) {}

  bool enabled() const { return operators_ > 0; }
  /// Whether tick `k` is one the operators decide at.
  bool decision_tick(Tick k) const { return enabled() && k % static_cast<Tick>(every_) == 0; }
  /// A participant reported tick `k` ready (ticks only move forward; a lower one is a new run).
  void ready(const std::string& participant, Tick k) { ready_[participant] = k; }
  /// Whether enough participants are ready for tick `k`.
  bool satisfied(Tick k) const { return missing(k) == 0; }
  /// How many of the expected operators have not reported `k` yet.
  int missing(Tick k) const {
    int n = 0;
    for (const auto& [who, t] : ready_) n += t >= k ? 1 : 0;
    return n >= operators_ ? 0 : operators_ - n;
  }

 private:
  int operators_;
  int every_;
  std::map<std::string, Tick> ready_;
};

}  // namespace usar::sim
