#pragma once

#include <cmath>
#include <cstdint>
#include <optional>

#include "common/core/sim_time.h"

namespace usar::trials {

/// Real time: when the simulated operator next looks at the console. The first look is at
/// once; after each, the next is `period_s` of sim time later (decision_period_s).
class DecisionTimer {
 public:
  explicit DecisionTimer(double period_s) : period_s_(period_s) {}

  /// Whether a decision is due at sim time `now`.
  bool due(SimTime now) const { return !next_ || now >= *next_; }
  /// The operator decided at sim time `now`.
  void decided(SimTime now) { next_ = now + SimTime::from_seconds(period_s_); }

 private:
  double period_s_;
  std::optional<SimTime> next_;
};

/// Lockstep: the simulated operator's decision ticks (0, every, 2 every, ...), how long it
/// waits for a view or a reply (wall seconds), and the counts that say a run was not
/// reproducible decision for decision. After the start it waits as long as the sim would wait
/// for a live peer (the view and the replies come from processes the sim waits for too, however
/// slow the machine makes them: common/lockstep/peer_wait.h), not the timeout for a gone one.
class LockstepRounds {
 public:
  /// `every`: sim.clock.lockstep_operator_every_ticks; `timeout_s`: sim.clock.lockstep_timeout_s;
  /// `wedged_s`: sim.clock.lockstep_wedged_s.
  LockstepRounds(Tick every, double timeout_s, double wedged_s)
      : every_(every), timeout_s_(timeout_s), wedged_s_(wedged_s) {}

  /// The tick the next decision is at.
  Tick tick() const { return tick_; }
  /// How long to wait for the whole view of tick(): ten timeouts for tick 0 (every service is
  /// still starting), the wedged bound after.
  double view_wait_s() const { return tick_ == 0 ? 10 * timeout_s_ : wedged_s_; }
  /// How long to wait for the reply to one command: the wedged bound.
  double reply_wait_s() const { return wedged_s_; }
  /// The decision of tick() is done (reported ready): on to the next decision tick.
  void next() { tick_ += every_; }

  /// Counts a decision on an incomplete view; true if it is one to log (the first, every 100th).
  bool count_incomplete_view() { return worth_logging(++incomplete_views_); }
  /// Counts a command left unanswered; true if it is one to log (the first, every 100th).
  bool count_unanswered() { return worth_logging(++unanswered_); }
  std::uint64_t incomplete_views() const { return incomplete_views_; }
  std::uint64_t unanswered() const { return unanswered_; }

 private:
  static bool worth_logging(std::uint64_t n) { return n == 1 || n % 100 == 0; }

  Tick every_;
  double timeout_s_;
  double wedged_s_;
  Tick tick_ = 0;
  std::uint64_t incomplete_views_ = 0;
  std::uint64_t unanswered_ = 0;
};

/// Whether the sim's operator period (`every` ticks of `tick_s`) differs from the model's
/// decision_period_s (s), so that the operator decides at the sim's ticks instead (a warning).
inline bool lockstep_period_differs(Tick every, double tick_s, double decision_period_s) {
  return std::abs(static_cast<double>(every) * tick_s - decision_period_s) > 1e-9;
}

}  // namespace usar::trials
