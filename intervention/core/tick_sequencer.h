#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "common/core/sim_time.h"
#include "common/lockstep/progress_gate.h"
#include "common/lockstep/protocol.h"
#include "common/lockstep/tick_sequencer.h"
#include "intervention/core/intervention_service.h"

namespace usar::intervention {

/// Lockstep: hands the service its inputs tick by tick and in one order, whatever order DDS
/// delivered them in, so that the alerts (their ids, their ticks and what they say) are the
/// same in every run of a trial (the trials' simulated operator acts on them). The service's
/// inputs on the protocol's lockstep::TickSequencer (its rules are there).
///
/// Tick t is complete once, for every robot of the team, its frame and its command of t are
/// here, its status if t is a status tick (a multiple of `status_every`), its victim candidates
/// if t is a candidates tick, and the sim's actuator state if t is a state tick (the streams
/// are published at exactly those ticks in lockstep trials: sim.publish.state_on_change and
/// controller.publish.status_on_stop are off); and the bridge's registry is decided through
/// t - `registry_delay` (once it has reported at all). It is then released in this order: the
/// registry entries due at t (decided + delay, by decided tick and victim id), the clock
/// samples of t, then robot by robot in id order its frame, actuator states, statuses,
/// candidates and command. Inputs without a tick (alert commands, liveliness, the fleet, a
/// registry removal) are not held: the caller hands them over at once. So is a timed input
/// whose tick was released without it (late; counted); a repeat of one it had is dropped.
class TickSequencer {
 public:
  struct Periods {
    int status_every = 1;
    int candidates_every = 1;
    int state_every = 1;
    Tick registry_delay = lockstep::kRegistryDelayTicks;
  };
  explicit TickSequencer(Periods p);

  /// The team (the world's robots). Nothing is released before it is known.
  void set_team(std::vector<std::string> robots) { seq_.set_team(std::move(robots)); }
  bool has_team() const { return seq_.has_team(); }

  /// Holds a timed input for its tick (of a status, candidates or state, the last that comes),
  /// or drops a repeat of a released tick (the sim republishes tick 0 until the run starts, and
  /// the controllers answer each repeat again). False: the caller hands it to the service now
  /// (no tick, or late: its tick was released without it).
  bool hold(const Input& in);
  /// The bridge's registry progress (RegistryProgress_) and its records' sequence numbers.
  lockstep::ProgressGate& registry() { return seq_.delayed_progress(); }

  /// Appends the next tick's inputs, in order, if it is complete; with `force`, whatever there
  /// is of it (the caller gave up waiting; counted). True if a tick was released.
  bool release(std::vector<Input>& out, bool force = false) { return seq_.release(out, force); }
  /// The tick release() waits for.
  Tick next_tick() const { return seq_.next_tick(); }
  /// What tick next_tick() still lacks, for a log line (empty = complete).
  std::string missing() const { return seq_.missing(); }
  /// Whether anything is held (a tick is waited for, not just the end of the run).
  bool holding() const { return seq_.holding(); }
  std::uint64_t forced() const { return seq_.forced(); }
  std::uint64_t late() const { return seq_.late(); }

 private:
  lockstep::TickSequencer<Input> seq_;
};

}  // namespace usar::intervention
