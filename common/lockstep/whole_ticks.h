#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "common/core/sim_time.h"

namespace usar::lockstep {

/// Assembles whole ticks from per-member samples that arrive member by member and not always in
/// tick order (a reader that matched a moment late gets the writer's durable history instance by
/// instance: robot_3's ticks 1-3, then robot_2's, ...), so that what is computed from them does
/// not depend on the order of delivery (the trials' ground truth: TruthObservation per robot).
/// Tick k goes out once every member's sample of it is here (members sorted by id). A tick still
/// incomplete when a sample `max_lag` ticks newer is here goes out as it is, and a missing tick
/// is skipped then (both counted in incomplete()); a sample for a tick already handed out is
/// dropped (late()).
template <class T>
class WholeTicks {
 public:
  using Ready = std::vector<std::pair<Tick, std::vector<T>>>;

  /// `members` samples per tick, from tick `first` on.
  WholeTicks(std::size_t members, Tick first, Tick max_lag = 50) : members_(members), next_(first), max_lag_(max_lag) {}

  /// Takes member `member`'s sample of tick `t` (a repeat replaces the earlier one); returns the
  /// ticks that are now whole (or overdue), oldest first.
  Ready add(Tick t, const std::string& member, T sample) {
    Ready out;
    if (t < next_) {
      ++late_;
      return out;
    }
    pending_[t][member] = std::move(sample);
    while (!pending_.empty()) {
      auto it = pending_.begin();
      const bool complete = it->first == next_ && it->second.size() >= members_;
      const bool overdue = pending_.rbegin()->first >= next_ + max_lag_;  // newest vs the tick due
      if (!complete && !overdue) break;
      if (!complete) ++incomplete_;
      std::vector<T> samples;
      for (auto& [id, s] : it->second) samples.push_back(std::move(s));
      out.emplace_back(it->first, std::move(samples));
      next_ = it->first + 1;
      pending_.erase(it);
    }
    return out;
  }
  std::uint64_t incomplete() const { return incomplete_; }
  std::uint64_t late() const { return late_; }

 private:
  std::size_t members_;
  Tick next_;
  Tick max_lag_;
  std::uint64_t incomplete_ = 0, late_ = 0;
  std::map<Tick, std::map<std::string, T>> pending_;
};

}  // namespace usar::lockstep
