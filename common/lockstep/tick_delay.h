#pragma once

#include <algorithm>
#include <cstdint>
#include <tuple>
#include <vector>

#include "common/core/sim_time.h"

namespace usar::lockstep {

/// Applies records a fixed number of ticks after the tick they were decided at, not when DDS
/// delivers them, so every run of a trial uses each at the same tick (the victim registry:
/// kRegistryDelayTicks after the bridge's decision, in the controllers and in the intervention
/// service). Records are handed out in (decided tick, key) order, records of equal both in the
/// order they came. One that arrives after it was due (its producer fell more than `delay` ticks
/// behind) is overdue: add() counts it late and due() hands it out at once.
template <class T>
class TickDelay {
 public:
  explicit TickDelay(Tick delay) : delay_(delay) {}

  /// Whether a record decided at `decided` would be late: due() has been called for its due tick
  /// (decided + delay) or a later one.
  bool overdue(Tick decided) const { return has_now_ && decided + delay_ <= now_; }
  /// Holds `item`, decided at tick `decided`, until it is due (counted late if overdue).
  void add(Tick decided, std::uint64_t key, T item) {
    if (overdue(decided)) ++late_;
    Item it{decided, key, std::move(item)};
    pending_.insert(std::upper_bound(pending_.begin(), pending_.end(), it, before), std::move(it));
  }
  /// Appends the records due at tick `now` (decided at or before now - delay) to `out`, in
  /// (decided tick, key) order; `now` never goes back (a lower one changes nothing).
  void due(Tick now, std::vector<T>& out) {
    now_ = std::max(now_, now);
    has_now_ = true;
    auto it = pending_.begin();
    while (it != pending_.end() && it->decided + delay_ <= now_) out.push_back(std::move((it++)->item));
    pending_.erase(pending_.begin(), it);
  }
  std::vector<T> due(Tick now) {
    std::vector<T> out;
    due(now, out);
    return out;
  }

  /// A new run (tick went back): forget what was pending.
  void reset() {
    pending_.clear();
    now_ = 0;
    has_now_ = false;
  }

  std::size_t pending() const { return pending_.size(); }
  std::uint64_t late() const { return late_; }
  Tick delay() const { return delay_; }

 private:
  struct Item {
    Tick decided;
    std::uint64_t key;
    T item;
  };
  static bool before(const Item& a, const Item& b) { return std::tie(a.decided, a.key) < std::tie(b.decided, b.key); }
  Tick delay_;
  Tick now_ = 0;
  bool has_now_ = false;
  std::uint64_t late_ = 0;
  std::vector<Item> pending_;
};

}  // namespace usar::lockstep
