#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace usar::bridge {

/// The thesis's workload measure (5.5): operator interactions, counted by
/// operator, robot and kind, once a command is accepted. A joystick is one
/// interaction per deflection (from release or idleness to the next release),
/// not one per 20 Hz message.
class InteractionCounter {
 public:
  using Clock = std::chrono::steady_clock;

  /// `joystick_idle_s`: a held joystick silent this long (wall s) starts a new deflection; none:
  /// only a release ends one (lockstep, where wall time says nothing about the operator's time:
  /// a wall-clock idleness made the counts depend on the machine's load).
  explicit InteractionCounter(std::optional<double> joystick_idle_s = 0.5) {
    if (joystick_idle_s)
      idle_ = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(*joystick_idle_s));
  }

  void count(const std::string& operator_id, const std::string& robot_id, const std::string& kind);
  /// A joystick message; counts when it starts a new deflection. Returns true if counted.
  bool joystick(const std::string& operator_id, const std::string& robot_id, bool released, Clock::time_point now);
  void rejected(const std::string& operator_id);

  struct Entry {
    std::string robot_id;
    std::string kind;
    std::uint64_t count = 0;
  };
  struct Snapshot {
    std::string operator_id;
    std::uint64_t total = 0;
    std::uint64_t rejected = 0;
    std::vector<Entry> entries;
  };
  std::vector<Snapshot> snapshot() const;
  /// Replaces the counts with `snapshots` (after a restart); joystick deflections start anew.
  void restore(const std::vector<Snapshot>& snapshots);
  std::uint64_t total(const std::string& operator_id) const;
  std::uint64_t count_of(const std::string& operator_id, const std::string& robot_id, const std::string& kind) const;
  /// Incremented on every change (for publishing on change).
  std::uint64_t version() const { return version_; }

 private:
  struct StickState {
    bool deflected = false;
    Clock::time_point last;
  };
  std::optional<Clock::duration> idle_;
  std::map<std::tuple<std::string, std::string, std::string>, std::uint64_t> counts_;
  std::map<std::string, std::uint64_t> rejected_;
  std::map<std::pair<std::string, std::string>, StickState> sticks_;
  std::uint64_t version_ = 0;
};

}  // namespace usar::bridge
