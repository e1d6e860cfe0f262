#pragma once

#include <algorithm>
#include <cstdint>
#include <tuple>
#include <vector>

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

/// Lockstep: whether every registry entry decided up to a tick has been received. The bridge
/// publishes its progress: every record decided up to a tick was written, the last with
/// sequence number S. Records of one writer arrive in the order they were written, so once
/// that progress and a record numbered S or later have arrived, nothing decided by then is
/// still on its way (the progress itself comes from another writer and may overtake them).
class RegistryGate {
 public:
  /// A registry record (or a disposal) with its writer's sequence number.
  void on_record(std::uint64_t sequence) { received_ = std::max(received_, sequence); }
  /// The bridge's newest progress (its samples arrive in order): decided through
  /// `decided_through`, written up to `sequence`.
  void on_progress(Tick decided_through, std::uint64_t sequence) {
    has_progress_ = true;
    through_ = decided_through;
    needed_ = sequence;
  }
  /// True once every entry decided at or before `tick` is here.
  bool complete_through(Tick tick) const { return has_progress_ && through_ >= tick && received_ >= needed_; }
  bool has_progress() const { return has_progress_; }
  Tick decided_through() const { return through_; }
  std::uint64_t needed_sequence() const { return needed_; }
  std::uint64_t received_sequence() const { return received_; }
  /// A new run: forget its progress until the bridge reports again (sequence numbers stay: they
  /// grow for as long as the bridge's writer lives).
  void reset() {
    has_progress_ = false;
    through_ = 0;
  }

 private:
  bool has_progress_ = false;
  Tick through_ = 0;
  std::uint64_t needed_ = 0;
  std::uint64_t received_ = 0;
};

}  // namespace usar::controller
