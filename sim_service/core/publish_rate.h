#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/core/sim_time.h"
#include "sim_service/core/sim_config.h"
#include "sim_service/core/simulation.h"

namespace usar::sim {

/// Which of the streams nothing needs at every tick the sim publishes at a tick (sim.publish).
/// The clock: every `clock_every_ticks`, and whenever the lockstep timeout count changed (a
/// recorder reads it from there). A robot's actuator state: every `state_every_ticks`, and
/// whenever something a reader acts on changed (safe stop, stop reason, refused or clamped
/// commands, deadline misses), so a safe stop is never reported late. Sensor frames and ground
/// truth are published every tick regardless.
class PublishRate {
 public:
  PublishRate(const PublishConfig& c, std::size_t robots)
      : clock_every_(static_cast<Tick>(c.clock_every_ticks)),
        state_every_(static_cast<Tick>(c.state_every_ticks)),
        on_change_(c.state_on_change),
        last_(robots) {}

  bool clock_due(Tick t, std::uint64_t lockstep_timeouts) {
    const bool due = t % clock_every_ == 0 || !timeouts_ || *timeouts_ != lockstep_timeouts;
    if (due) timeouts_ = lockstep_timeouts;
    return due;
  }

  bool state_due(std::size_t robot, Tick t, const ActuatorState& a) {
    if (robot >= last_.size()) return true;
    std::optional<Flags>& last = last_[robot];
    const bool changed = !last || !last->same(a);
    if (changed) last = Flags{a.safe_stopped, a.stop_reason, a.refused, a.clamped, a.deadline_misses};  // copied only then
    return (changed && on_change_) || t % state_every_ == 0;
  }

 private:
  struct Flags {
    bool safe_stopped = false;
    std::string stop_reason;
    std::uint32_t refused = 0, clamped = 0, deadline_misses = 0;
    bool same(const ActuatorState& a) const {
      return safe_stopped == a.safe_stopped && stop_reason == a.stop_reason && refused == a.refused &&
             clamped == a.clamped && deadline_misses == a.deadline_misses;
    }
  };
  Tick clock_every_, state_every_;
  bool on_change_;
  std::optional<std::uint64_t> timeouts_;
  std::vector<std::optional<Flags>> last_;
};

}  // namespace usar::sim
