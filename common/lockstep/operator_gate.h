#pragma once

#include <map>
#include <string>

#include "common/core/sim_time.h"
#include "common/lockstep/peer_wait.h"

namespace usar::lockstep {

/// The sim's second gate, with operators in the lockstep (sim.clock.lockstep_operators): at each
/// of their decision ticks (every `every` ticks from 0) the next tick waits until `operators`
/// participants have reported that tick ready (LockstepReady_): they saw it, acted, and had their
/// commands answered.
class OperatorGate {
 public:
  OperatorGate(int operators, int every) : operators_(operators), every_(every < 1 ? 1 : every) {}

  bool enabled() const { return operators_ > 0; }
  /// Whether tick `k` is one the operators decide at.
  bool decision_tick(Tick k) const { return enabled() && k % static_cast<Tick>(every_) == 0; }
  /// A participant reported tick `k` ready (ticks only move forward; a lower one is a new run).
  void ready(const std::string& participant, Tick k) { ready_[participant] = k; }
  /// Whether enough participants are ready for tick `k` (always, with no operators).
  bool satisfied(Tick k) const { return missing(k) == 0; }
  /// How many of the expected operators have not reported `k` yet.
  int missing(Tick k) const {
    int n = 0;
    for (const auto& [who, t] : ready_) n += t >= k ? 1 : 0;
    return n >= operators_ ? 0 : operators_ - n;
  }
  /// Of missing(k), how many are operators that reported before and are alive by `liveness`
  /// (PeerWait waits for those as long as they live; the others are gone or never came).
  int missing_alive(Tick k, const PeerLiveness& liveness) const {
    int alive = 0;
    for (const auto& [who, t] : ready_) alive += t < k && liveness.alive(who) ? 1 : 0;
    const int m = missing(k);
    return alive < m ? alive : m;
  }

 private:
  int operators_;
  int every_;
  std::map<std::string, Tick> ready_;
};

}  // namespace usar::lockstep
