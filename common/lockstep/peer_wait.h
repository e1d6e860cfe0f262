#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>

#include "common/core/sim_time.h"

namespace usar::lockstep {

/// A DDS writer, by its 16-byte handle (converted at the edge: dds::handle_key).
using WriterKey = std::array<std::uint8_t, 16>;

/// Whether each peer a gate waits for (a robot's controller, an operator) is still there. A peer
/// is alive while the writer that sent its last answer is matched (DDS discovery drops a writer
/// whose participant stopped announcing for dds.discovery.lease_s, or that left) and no
/// supervisor (the launcher, rt/usar/launch/services) has said its process is not running. A
/// peer that never answered is gone. The machine's load does not change any of this: a slow or
/// stopped process (SIGSTOP) keeps its writers matched for the lease. The bridge applies the same
/// idea to the recipients of the commands it forwards over its own writers' matched readers
/// (bridge::RouteGate::reaches(), which says why it is not this class).
class PeerLiveness {
 public:
  /// `peer`'s answer came from writer `w` (it is that writer's from now on).
  void answered_by(const std::string& peer, const WriterKey& w) {
    if (dead_.count(w)) return;  // a late sample of a writer a supervisor declared dead
    writer_[peer] = w;
  }
  /// Discovery matched writer `w` (or lost it: `matched` false, for good).
  void writer_matched(const WriterKey& w, bool matched) {
    if (matched) {
      if (!dead_.count(w)) matched_.insert(w);
    } else {
      matched_.erase(w);
      dead_.insert(w);
    }
  }
  /// A supervisor says `peer`'s process runs (`running`) or not (exited, restarting, down). Not
  /// running: its writer is dead even while discovery still lists it (a killed process is only
  /// dropped after the lease); a restarted process answers from a new writer.
  void supervisor_says(const std::string& peer, bool running) {
    if (running) return;
    const auto it = writer_.find(peer);
    if (it == writer_.end()) return;
    matched_.erase(it->second);
    dead_.insert(it->second);
    writer_.erase(it);
  }
  /// Whether `peer` is alive (see the class comment).
  bool alive(const std::string& peer) const {
    const auto it = writer_.find(peer);
    return it != writer_.end() && matched_.count(it->second) > 0;
  }

 private:
  std::map<std::string, WriterKey> writer_;  ///< per peer: the writer of its last answer
  std::set<WriterKey> matched_;
  std::set<WriterKey> dead_;  ///< unmatched or declared dead: never alive again
};

/// What a gate does while some peers have not answered the tick it waits at.
enum class WaitVerdict {
  kWait,    ///< keep waiting: a missing peer is alive, or the missing are gone for less than the timeout
  kGoOn,    ///< start the next tick without them: every missing peer is gone, for the timeout (counted)
  kWedged,  ///< a missing peer is alive but silent for the wedged bound: a named failure, the run stops
};

/// "wait", "go on", "wedged".
inline const char* verdict_name(WaitVerdict v) {
  switch (v) {
    case WaitVerdict::kWait: return "wait";
    case WaitVerdict::kGoOn: return "go on";
    case WaitVerdict::kWedged: return "wedged";
  }
  return "?";
}

/// The lockstep's waiting rule at one gate (the sim's barrier, its operator gate), for one tick at
/// a time, in wall seconds on any monotonic clock (the caller's). A gate waits for a live peer as
/// long as it takes, so a run's ticks do not depend on how loaded the machine is; it gives up
/// only on peers that are gone, after `gone_timeout_s` (sim.clock.lockstep_timeout_s; counted,
/// as a killed controller's robots must not stop the others); and a live peer silent for
/// `wedged_s` (sim.clock.lockstep_wedged_s) is a failure, not a timeout.
class PeerWait {
 public:
  PeerWait(double gone_timeout_s, double wedged_s) : gone_timeout_s_(gone_timeout_s), wedged_s_(wedged_s) {}

  /// Starts waiting at `now_s` for the answers of a new tick.
  void begin(double now_s) {
    since_ = now_s;
    gone_waiting_ = false;
  }
  /// With `alive_missing` live and `gone_missing` gone peers still to answer at `now_s`. Nothing
  /// missing is kGoOn (the tick is complete).
  WaitVerdict decide(double now_s, std::size_t alive_missing, std::size_t gone_missing) {
    if (alive_missing > 0) {
      gone_waiting_ = false;  // the gone ones' time counts once only they are left
      return now_s - since_ >= wedged_s_ ? WaitVerdict::kWedged : WaitVerdict::kWait;
    }
    if (gone_missing == 0) return WaitVerdict::kGoOn;
    if (!gone_waiting_) {
      gone_waiting_ = true;
      gone_since_ = now_s;
    }
    return now_s - gone_since_ >= gone_timeout_s_ ? WaitVerdict::kGoOn : WaitVerdict::kWait;
  }
  /// When decide() next needs to be asked even if nothing changes (wall seconds, the caller's clock).
  double next_check_s(double now_s) const {
    const double wedge = since_ + wedged_s_;
    const double gone = gone_waiting_ ? gone_since_ + gone_timeout_s_ : wedge;
    const double at = gone < wedge ? gone : wedge;
    return at > now_s ? at : now_s;
  }
  /// How long the current tick has been waited for at `now_s`.
  double waited_s(double now_s) const { return now_s - since_; }

 private:
  double gone_timeout_s_;
  double wedged_s_;
  double since_ = 0.0;
  bool gone_waiting_ = false;  ///< only gone peers are missing, since gone_since_
  double gone_since_ = 0.0;
};

/// Whether a consumer that has waited `waited_s` for the inputs of tick `waiting_for` may take the
/// tick as it is (the intervention service's TickSequencer): once the sim has started a later
/// tick (`newest_sim_tick`, from its clock; none yet: nothing) the sim has had or given up on every
/// answer of it, so a missing input is from a peer that is gone, and `timeout_s` (the lockstep
/// timeout) applies; while the sim still waits at `waiting_for` (a live peer, however slow), only
/// `wedged_s` does.
inline bool may_force_tick(Tick waiting_for, const std::optional<Tick>& newest_sim_tick, double waited_s,
                           double timeout_s, double wedged_s) {
  if (waited_s >= wedged_s) return true;
  return newest_sim_tick && *newest_sim_tick > waiting_for && waited_s > timeout_s;
}

/// A consumer's side of may_force_tick, over its rounds (the intervention service's loop): which
/// tick it waits for since when, and the newest tick the sim announced; wall seconds on any
/// monotonic clock (the caller's).
class TickForcing {
 public:
  TickForcing(double timeout_s, double wedged_s) : timeout_s_(timeout_s), wedged_s_(wedged_s) {}

  /// Starts waiting at `now_s` for tick 0.
  void begin(double now_s) {
    waiting_for_ = 0;
    since_ = now_s;
  }
  /// The sim announced tick `t` (its clock; ticks arrive in any order, the newest counts).
  void sim_at(Tick t) { newest_sim_tick_ = newest_sim_tick_ && *newest_sim_tick_ > t ? *newest_sim_tick_ : t; }
  /// The consumer waits for tick `next` at `now_s` (each round, before it releases): a tick other
  /// than the one waited for so far starts its wait now.
  void waiting_for(Tick next, double now_s) {
    if (next == waiting_for_) return;
    waiting_for_ = next;
    since_ = now_s;
  }
  /// Whether the tick waited for may be taken as it is at `now_s` (may_force_tick).
  bool may_force(double now_s) const {
    return may_force_tick(waiting_for_, newest_sim_tick_, now_s - since_, timeout_s_, wedged_s_);
  }

 private:
  double timeout_s_;
  double wedged_s_;
  std::optional<Tick> newest_sim_tick_;
  Tick waiting_for_ = 0;
  double since_ = 0.0;
};

}  // namespace usar::lockstep
