#pragma once

#include <cstddef>
#include <cstdint>

#include "common/core/sim_time.h"
#include "sim_service/core/publish_rate.h"
#include "sim_service/core/sim_config.h"
#include "sim_service/core/simulation.h"

namespace usar::sim {

/// Where one robot's actuator state goes in a tick's output (sim.publish.robot_states).
struct StateRoute {
  bool per_robot = false;  ///< rt/usar/sim_robot_state: one sample of its own, written at once
  bool batch = false;      ///< into the tick's rt/usar/sim_robot_states sample (written once per tick)
  bool any() const { return per_robot || batch; }
  bool operator==(const StateRoute& o) const { return per_robot == o.per_robot && batch == o.batch; }
};

/// What goes into a tick's output besides the frames and ground truth (which go out every
/// tick): the clock, and which robots' actuator states on which stream (per robot, batch or
/// both: robot_states_stream(); when: PublishRate). The sim node asks once per robot and
/// writes what it is told (sim_service/node/state_streams.h). Plain data; no call throws,
/// state() copies a robot's flags only when they changed.
class TickOutput {
 public:
  /// The streams of `c` (lockstep: per robot) for `robots` robots.
  TickOutput(const SimConfig& c, std::size_t robots);

  /// Whether any state goes out per robot, in batches (the node makes the writers it needs).
  bool per_robot() const { return streams_.per_robot; }
  bool batched() const { return streams_.batch; }

  /// Robot `robot`'s state `a` in tick `t`'s regular output: on the configured streams if it is
  /// due (its period, or a change a reader acts on), nowhere otherwise.
  StateRoute state(std::size_t robot, Tick t, const ActuatorState& a);
  /// A robot's state out of the tick's cycle (a deadline lapse, reported at once): always,
  /// on the configured streams.
  StateRoute lapse() const { return streams_; }
  /// Whether tick `t`'s output carries the clock (`lockstep_timeouts` so far: a change is news).
  bool clock(Tick t, std::uint64_t lockstep_timeouts) { return rate_.clock_due(t, lockstep_timeouts); }

 private:
  StateRoute streams_;
  PublishRate rate_;
};

}  // namespace usar::sim
