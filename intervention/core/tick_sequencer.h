#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/core/progress_gate.h"
#include "common/core/sim_time.h"
#include "intervention/core/intervention_service.h"

namespace usar::intervention {

/// Lockstep: hands the service its inputs tick by tick and in one order, whatever order DDS
/// delivered them in, so that the alerts (their ids, their ticks and what they say) are the
/// same in every run of a trial (the trials' simulated operator acts on them).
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
    Tick registry_delay = 10;
  };
  explicit TickSequencer(Periods p);

  /// The team (the world's robots). Nothing is released before it is known.
  void set_team(std::vector<std::string> robots);
  bool has_team() const { return !team_.empty(); }

  /// Holds a timed input for its tick (of a status, candidates or state, the last that comes),
  /// or drops a repeat of a released tick (the sim republishes tick 0 until the run starts, and
  /// the controllers answer each repeat again). False: the caller hands it to the service now
  /// (no tick, or late: its tick was released without it).
  bool hold(const Input& in);
  /// The bridge's registry progress (RegistryProgress_) and its records' sequence numbers.
  ProgressGate& registry() { return registry_; }

  /// Appends the next tick's inputs, in order, if it is complete; with `force`, whatever there
  /// is of it (the caller gave up waiting; counted). True if a tick was released.
  bool release(std::vector<Input>& out, bool force = false);
  /// The tick release() waits for.
  Tick next_tick() const { return next_; }
  /// What tick next_tick() still lacks, for a log line (empty = complete).
  std::string missing() const;
  /// Whether anything is held (a tick is waited for, not just the end of the run).
  bool holding() const { return !held_.empty() || !registry_due_.empty(); }
  std::uint64_t forced() const { return forced_; }
  std::uint64_t late() const { return late_; }

 private:
  struct RobotTick {
    std::optional<FrameInput> frame;
    std::optional<CommandInput> command;
    std::optional<StatusInput> status;  ///< of each, the last that came (a repeat replaces it)
    std::optional<CandidatesInput> candidates;
    std::optional<SimStateInput> state;
  };
  struct TickInputs {
    std::vector<ClockInput> clock;
    std::map<std::string, RobotTick> robots;
  };
  bool complete(std::string* why) const;
  static bool due(Tick t, int every) { return t % static_cast<Tick>(every) == 0; }

  Periods p_;
  std::vector<std::string> team_;
  Tick next_ = 0;
  std::map<Tick, TickInputs> held_;
  std::multimap<std::pair<Tick, std::uint32_t>, RegistryInput> registry_due_;  ///< by (due tick, victim id)
  ProgressGate registry_;
  std::set<Tick> forced_ticks_;  ///< released incomplete (an input of one that comes later is late)
  std::uint64_t forced_ = 0, late_ = 0;
};

}  // namespace usar::intervention
