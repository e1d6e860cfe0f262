#pragma once

#include <algorithm>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "common/core/sim_time.h"
#include "common/lockstep/progress_gate.h"
#include "common/lockstep/tick_delay.h"

namespace usar::lockstep {

/// One stream each member of a team sends at some ticks (a robot's sensor frame, its command,
/// ...): required at the ticks that are multiples of `every`, as the stream is published at
/// exactly those ticks in lockstep.
struct TickStream {
  std::string name;  ///< as missing() names it ("frame")
  int every = 1;
};

/// Hands a consumer its inputs tick by tick and in one order, whatever order DDS delivered them
/// in, so that what it decides from them is the same in every run of a trial (the intervention
/// service's alerts: intervention/core/tick_sequencer.h wraps this for its inputs).
///
/// Tick t is complete once, for every member of the team, its input of every stream required at
/// t is here, and the delayed records used at t are (decided through t - delay, by the delayed
/// producer's ProgressGate, once that producer has reported at all). It is then released in this
/// order: the delayed records due at t (TickDelay: by decided tick and key), the shared inputs of
/// t (no member's: the clock), then member by member in id order its inputs in `release_order`.
/// An input for a tick already released is a repeat and dropped (the sim republishes tick 0
/// until the run starts, and the controllers answer each repeat again), unless that tick was
/// released incomplete (forced: the caller gave up waiting): then it is late, counted, and the
/// caller hands it over at once.
template <class T>
class TickSequencer {
 public:
  /// `streams` in the order missing() checks them; `release_order` the order of a member's
  /// inputs of one tick (indices into `streams`, each once); records named `delayed_name` apply
  /// `delay` ticks after their decision.
  TickSequencer(std::vector<TickStream> streams, std::vector<std::size_t> release_order, std::string delayed_name,
                Tick delay)
      : streams_(std::move(streams)),
        release_order_(std::move(release_order)),
        delayed_name_(std::move(delayed_name)),
        delayed_(delay) {
    for (auto& s : streams_) s.every = std::max(1, s.every);
  }

  /// The team. Nothing is released before it is known.
  void set_team(std::vector<std::string> members) {
    std::sort(members.begin(), members.end());
    team_ = std::move(members);
  }
  bool has_team() const { return !team_.empty(); }

  /// Holds member `member`'s input `v` of stream `stream` for tick `t` (of each, the last that
  /// comes). True: held, or a repeat of a released tick, dropped. False: late (its tick was
  /// released incomplete; counted): the caller hands it over now.
  bool hold(std::size_t stream, const std::string& member, Tick t, const T& v) {
    if (t < next_) {
      if (!forced_ticks_.count(t)) return true;
      ++late_;
      return false;
    }
    auto& slots = held_[t].members[member];
    slots.resize(streams_.size());
    slots[stream] = v;
    return true;
  }
  /// Holds `v`, an input of tick `t` from no member, released before the members' inputs. False
  /// for a tick already released (after its tick's inputs it changes nothing then).
  bool hold_shared(Tick t, const T& v) {
    if (t < next_) return false;
    held_[t].shared.push_back(v);
    return true;
  }
  /// Holds `v`, a record decided at tick `decided` (ordered by `key` among one tick's), until its
  /// due tick. False: late (that tick was released; counted): the caller hands it over now.
  bool hold_delayed(Tick decided, std::uint64_t key, const T& v) {
    if (delayed_.overdue(decided)) {
      ++late_;
      return false;
    }
    delayed_.add(decided, key, v);
    return true;
  }
  /// The delayed records' producer's progress, and their sequence numbers.
  ProgressGate& delayed_progress() { return progress_; }

  /// Appends the next tick's inputs, in order, if it is complete; with `force`, whatever there
  /// is of it (the caller gave up waiting; counted). True if a tick was released.
  bool release(std::vector<T>& out, bool force = false) {
    const Tick t = next_;
    if (team_.empty() || !complete(nullptr)) {
      if (!force || team_.empty()) return false;
      ++forced_;
      forced_ticks_.insert(t);
    }
    delayed_.due(t, out);
    const auto h = held_.find(t);
    if (h != held_.end()) {
      for (auto& s : h->second.shared) out.push_back(std::move(s));
      // Member by member in id order (a map's order), the team's and any other that sent something.
      for (auto& [id, slots] : h->second.members)
        for (const std::size_t i : release_order_)
          if (slots[i]) out.push_back(std::move(*slots[i]));
      held_.erase(h);
    }
    ++next_;
    return true;
  }
  /// The tick release() waits for.
  Tick next_tick() const { return next_; }
  /// What tick next_tick() still lacks, for a log line (empty = complete).
  std::string missing() const {
    std::string why;
    complete(&why);
    return why;
  }
  /// Whether anything is held (a tick is waited for, not just the end of the run).
  bool holding() const { return !held_.empty() || delayed_.pending() > 0; }
  std::uint64_t forced() const { return forced_; }
  std::uint64_t late() const { return late_; }

 private:
  struct TickInputs {
    std::vector<T> shared;
    std::map<std::string, std::vector<std::optional<T>>> members;  ///< per stream
  };

  bool complete(std::string* why) const {
    if (team_.empty()) {
      if (why) *why = "the team (world info)";
      return false;
    }
    bool ok = true;
    auto lack = [&](const std::string& what) {
      ok = false;
      if (why) *why += (why->empty() ? "" : ", ") + what;
    };
    const Tick t = next_;
    const auto h = held_.find(t);
    for (const auto& id : team_) {
      const std::vector<std::optional<T>>* slots = nullptr;
      if (h != held_.end()) {
        const auto it = h->second.members.find(id);
        if (it != h->second.members.end()) slots = &it->second;
      }
      for (std::size_t i = 0; i < streams_.size(); ++i)
        if (t % static_cast<Tick>(streams_[i].every) == 0 && (!slots || !(*slots)[i])) lack(id + " " + streams_[i].name);
      if (!ok && !why) return false;
    }
    if (!progress_.covers_delayed(t, delayed_.delay()))
      lack(delayed_name_ + " through tick " + std::to_string(t - delayed_.delay()));
    if (why && !ok) *why = "tick " + std::to_string(t) + ": " + *why;
    return ok;
  }

  std::vector<TickStream> streams_;
  std::vector<std::size_t> release_order_;
  std::string delayed_name_;
  std::vector<std::string> team_;
  Tick next_ = 0;
  std::map<Tick, TickInputs> held_;
  TickDelay<T> delayed_;
  ProgressGate progress_;
  std::set<Tick> forced_ticks_;  ///< released incomplete (an input of one that comes later is late)
  std::uint64_t forced_ = 0, late_ = 0;
};

}  // namespace usar::lockstep
