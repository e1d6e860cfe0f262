#pragma once

#include <cstdint>

#include "common/core/sim_time.h"
#include "common/lockstep/protocol.h"

namespace usar::controller {

/// Lockstep: the longest a tick waits for the bridge's registry decisions (wall seconds).
inline constexpr double kRegistryWaitS = 0.25;
/// Lockstep: after this many ticks of one simulation run timed out waiting, it waits no more.
inline constexpr int kRegistryWaitGiveUp = 20;

/// Lockstep: the budget of the controller's waits for the bridge's registry decisions (the
/// entries due at tick t were decided by t - lockstep::kRegistryDelayTicks). A bridge that does
/// not keep up is waited for at most kRegistryWaitS per tick, and after kRegistryWaitGiveUp such
/// ticks not at all (the run goes on as fast as before, not reproducibly): at most 5 s per run.
/// No middleware; called in the control loop (never throws, never allocates).
class RegistryWaitBudget {
 public:
  /// Whether tick `t` may wait: it has entries that can be due, and this run has not given up.
  bool applies(Tick t) const {
    return t >= lockstep::kRegistryDelayTicks && run_timeouts_ < kRegistryWaitGiveUp;
  }
  /// A tick starts waiting (the entries it needs are not all here).
  void waiting() { ++waits_; }

  struct Timeout {
    bool log;      ///< the first, every 100th and the giving-up timeout are logged
    bool give_up;  ///< this run waits no more
  };
  /// A tick's wait ran out (or the controller stops).
  Timeout timed_out() {
    ++timeouts_;
    const bool give_up = ++run_timeouts_ >= kRegistryWaitGiveUp;
    return {timeouts_ == 1 || timeouts_ % 100 == 0 || give_up, give_up};
  }
  /// A new simulation run: waiting is on again.
  void new_run() { run_timeouts_ = 0; }

  std::uint64_t waits() const { return waits_; }        ///< ticks that waited, all runs
  std::uint64_t timeouts() const { return timeouts_; }  ///< of those, timed out

 private:
  std::uint64_t waits_ = 0, timeouts_ = 0;
  int run_timeouts_ = 0;
};

}  // namespace usar::controller
