#pragma once

#include <algorithm>
#include <cstdint>
#include <tuple>
#include <vector>

#include "common/core/progress_gate.h"
#include "common/core/sim_time.h"
#include "robot_controller/core/perception/victims.h"

namespace usar::controller {

/// Lockstep: applies the shared victim registry at a fixed number of ticks
/// after the tick the bridge decided each entry at, not when DDS delivers it,
/// so a trial's robots learn of a label at the same tick in every run. An
/// entry that arrives after it was due (the bridge fell more than `delay`
/// ticks behind) is applied at once and counted as late.
class RegistryDelay {
 public:
  explicit RegistryDelay(Tick delay) : delay_(delay) {}

  void add(const RegistryEntry& e, Tick decided) {
    if (has_now_ && decided + delay_ <= now_) ++late_;
    // Kept in (decided tick, victim id) order, so due() only takes from the front.
    const Item item{decided, e};
    pending_.insert(std::upper_bound(pending_.begin(), pending_.end(), item, before), item);
  }

  /// Entries due at tick `now`, in (decided tick, victim id) order.
  std::vector<RegistryEntry> due(Tick now) {
    now_ = std::max(now_, now);
    has_now_ = true;
    std::vector<RegistryEntry> out;
    auto it = pending_.begin();
    while (it != pending_.end() && it->decided + delay_ <= now_) out.push_back((it++)->entry);
    pending_.erase(pending_.begin(), it);
    return out;
  }

  /// A new run (tick went back): forget what was pending.
  void reset() {
    pending_.clear();
    now_ = 0;
    has_now_ = false;
  }

  std::uint64_t late() const { return late_; }
  Tick delay() const { return delay_; }

 private:
  struct Item {
    Tick decided;
    RegistryEntry entry;
  };
  static bool before(const Item& a, const Item& b) {
    return std::tie(a.decided, a.entry.victim_id) < std::tie(b.decided, b.entry.victim_id);
  }
  Tick delay_;
  Tick now_ = 0;
  bool has_now_ = false;
  std::uint64_t late_ = 0;
  std::vector<Item> pending_;
};

/// Lockstep: whether every registry entry decided up to a tick has been received (the
/// bridge's RegistryProgress_ over its registry writer; common/core/progress_gate.h).
using RegistryGate = ProgressGate;

}  // namespace usar::controller
