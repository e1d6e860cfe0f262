#pragma once

#include <algorithm>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/core/sim_time.h"

namespace usar::lockstep {

/// Releases per-robot batches in (tick, robot) order, once every expected robot has reported a
/// tick at least as new, so what is built from them does not depend on the order in which DDS
/// happened to deliver them (the bridge: victim candidates, from which it numbers and merges the
/// registry). A robot that stays silent holds nothing back for more than `max_lag` ticks:
/// batches that old are released anyway (counted).
template <class T>
class TickOrdered {
 public:
  struct Batch {
    Tick tick = 0;
    std::string robot;
    T data;
  };

  explicit TickOrdered(const std::vector<std::string>& robots, Tick max_lag = 50) : max_lag_(max_lag) {
    for (const auto& r : robots) newest_[r];  // expected: holds everything back until it reports
  }

  void add(const std::string& robot, Tick tick, T data) {
    auto& newest = newest_[robot];
    newest = std::max(newest.value_or(tick), tick);
    newest_overall_ = std::max(newest_overall_, tick);
    pending_[{tick, robot}] = std::move(data);  // a repeated (tick, robot) replaces the earlier one
  }

  /// The batches that are ready, oldest tick first, robots in name order.
  std::vector<Batch> release() {
    // Every batch up to the oldest newest tick of the robots, none while one has not reported:
    // a robot that has not reported may still send tick 0 (a value_or(0) here released the tick-0
    // batches of the first robots to report, in the order they came, and published the registry
    // "decided through 0" before it was: the operator's tick-0 view then had the tick-0 victims
    // in some runs and not in others).
    bool all_reported = true;
    Tick watermark = newest_overall_;
    for (const auto& [robot, t] : newest_) {
      if (!t) all_reported = false;
      else watermark = std::min(watermark, *t);
    }
    const bool any_stale = newest_overall_ > max_lag_;
    const Tick stale = any_stale ? newest_overall_ - max_lag_ : 0;
    std::vector<Batch> out;
    for (auto it = pending_.begin(); it != pending_.end();) {
      const Tick t = it->first.first;
      if ((!all_reported || t > watermark) && (!any_stale || t > stale)) break;
      out.push_back({t, it->first.second, std::move(it->second)});
      it = pending_.erase(it);
    }
    if (any_stale && (!all_reported || stale > watermark) && !out.empty() &&
        (!all_reported || out.back().tick > watermark))
      ++stale_releases_;
    if (all_reported || any_stale) {
      released_through_ = std::max({released_through_, all_reported ? watermark : Tick{0}, stale});
      released_any_ = true;
    }
    return out;
  }

  std::size_t pending() const { return pending_.size(); }
  /// After release(): every batch up to this tick has been released. Each robot's ticks only
  /// grow, so none up to it can still come (except from a robot silent for over `max_lag` ticks).
  Tick released_through() const { return released_through_; }
  /// Whether released_through() means anything yet: every robot has reported (or one was silent
  /// for over `max_lag` ticks). Before, not even tick 0 is decided.
  bool released_any() const { return released_any_; }
  /// How many release() calls let batches go only because they were `max_lag` ticks old.
  std::uint64_t stale_releases() const { return stale_releases_; }
  /// The newest tick each expected or seen robot reported (none: never).
  const std::map<std::string, std::optional<Tick>>& newest() const { return newest_; }

 private:
  Tick max_lag_;
  Tick newest_overall_ = 0;
  Tick released_through_ = 0;
  bool released_any_ = false;
  std::uint64_t stale_releases_ = 0;
  std::map<std::string, std::optional<Tick>> newest_;  ///< per robot; empty until it reports
  std::map<std::pair<Tick, std::string>, T> pending_;
};

}  // namespace usar::lockstep
