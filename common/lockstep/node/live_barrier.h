#pragma once

#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "common/core/sim_time.h"
#include "common/lockstep/barrier.h"
#include "common/lockstep/operator_gate.h"
#include "common/lockstep/peer_wait.h"

namespace usar::dds {
class Participant;
}

namespace usar::lockstep::node {

/// Wall seconds on the steady clock: what the lockstep's waits (PeerWait, TickForcing) count in.
double wall_s();

/// The sim's side of the lockstep's waiting, in one place: its Barrier (every robot's command for
/// tick k) and OperatorGate (every operator's LockstepReady_ at a decision tick), each waiting by
/// PeerWait's rule on PeerLiveness, which this class feeds from every source it has: the match
/// events of the command writers (the sim's command readers' listener, command_match()), the
/// writers of the answers (answered()), the ready topic (its ReadyReader) and the launcher's
/// rt/usar/launch/services. The decisions are the core's (peer_wait.h, barrier.h,
/// operator_gate.h); this owns the DDS sources and the wait loop.
///
/// It waits on the sim's inbox (its mutex and condition variable: the commands arrive there, in
/// the sim's CommandIntake); every DDS listener here takes that mutex and notifies the variable.
class LiveBarrier {
 public:
  struct Settings {
    std::vector<std::string> robots;  ///< the barrier's peers, by robot index (the sim's robot ids)
    double timeout_s = 2.0;           ///< sim.clock.lockstep_timeout_s: for a peer that is gone
    double wedged_s = 120.0;          ///< sim.clock.lockstep_wedged_s: for a live peer, then a failure
    int operators = 0;                ///< sim.clock.lockstep_operators (0: no operator gate)
    int operator_every_ticks = 1;     ///< sim.clock.lockstep_operator_every_ticks
  };
  /// Feeds `barrier` every answer that arrived (robot index, tick); called with the inbox's mutex held.
  using Answers = std::function<void(Barrier& barrier)>;
  /// Whether the run is stopping (a wait returns at once then).
  using Stopping = std::function<bool()>;

  /// Opens the ready reader (with operators) and the launcher's services reader on `p`.
  LiveBarrier(dds::Participant& p, Settings settings, std::mutex& inbox_mutex, std::condition_variable& inbox_cv,
              Answers answers, Stopping stopping);
  /// Closes its readers first (their listeners use the rest).
  ~LiveBarrier();
  LiveBarrier(const LiveBarrier&) = delete;
  LiveBarrier& operator=(const LiveBarrier&) = delete;

  /// The listener for the sim's command readers' match events (Fast DDS's thread): a command
  /// writer matched, or was lost (left, or its participant's lease ran out).
  std::function<void(const eprosima::fastdds::dds::SubscriptionMatchedStatus&)> command_match();
  /// Robot `robot`'s accepted command came from writer `writer` (a sample's publication_handle).
  /// Call with the inbox's mutex held (where the intake accepted it); the caller notifies.
  void answered(std::size_t robot, const eprosima::fastrtps::rtps::InstanceHandle_t& writer);

  /// The start: waits at most `timeout_s` (wall) for every robot's answer to tick `k`; true once all answered.
  bool start(Tick k, double timeout_s);
  /// Whether every operator reported tick `k` ready (always, with no operators).
  bool operators_ready(Tick k);
  /// Whether operators are in the lockstep (sim.clock.lockstep_operators > 0).
  bool operators_enabled() const { return settings_.operators > 0; }
  /// How many robots have not answered the tick the barrier waits at (the loop's thread).
  std::size_t missing() const { return barrier_.missing(); }

  /// Once per tick, after tick `k`'s frames went out (the loop's thread): returns once every robot
  /// answered `k` and, at an operator decision tick, every operator reported it ready, or the
  /// missing are gone for sim.clock.lockstep_timeout_s (tick 0's operators: the start's bound),
  /// counted in timeouts() and logged; or at once when the run is stopping. Throws
  /// std::runtime_error "lockstep wedged: ..." for a live peer silent for sim.clock.lockstep_wedged_s.
  void wait(Tick k);
  /// The ticks that started without every answer (robots' and operators').
  std::uint64_t timeouts() const { return timeouts_; }
  /// Of timeouts(), those of an operator.
  std::uint64_t operator_timeouts() const { return operator_timeouts_; }

 private:
  struct Sources;
  void on_writer(const WriterKey& w, bool matched);
  void wait_commands(Tick k);
  void wait_operators(Tick k, double gone_timeout_s);
  template <class Missing, class What>
  WaitVerdict wait_peers(std::unique_lock<std::mutex>& lock, double gone_timeout_s, const Missing& missing,
                         const What& what);

  Settings settings_;
  std::mutex& inbox_mutex_;
  std::condition_variable& inbox_cv_;
  Answers answers_;
  Stopping stopping_;
  Barrier barrier_;
  PeerLiveness liveness_;     ///< under inbox_mutex_
  OperatorGate operator_gate_;  ///< under inbox_mutex_
  std::uint64_t timeouts_ = 0;
  std::uint64_t operator_timeouts_ = 0;
  std::unique_ptr<Sources> sources_;  ///< last: its listeners use the members above
};

/// The intervention service's side: when the tick its TickSequencer waits for may go incomplete
/// (TickForcing over may_force_tick), on the wall clock the sim's gates wait on.
class LiveRelease {
 public:
  /// `timeout_s`, `wedged_s`: sim.clock.lockstep_timeout_s, lockstep_wedged_s. Waits for tick 0 from now.
  LiveRelease(double timeout_s, double wedged_s) : forcing_(timeout_s, wedged_s) { forcing_.begin(wall_s()); }
  /// Starts waiting for tick 0 now (the run starts).
  void begin() { forcing_.begin(wall_s()); }
  /// The sim's clock announced tick `t`.
  void sim_at(Tick t) { forcing_.sim_at(t); }
  /// Each round, before releasing: the sequencer waits for tick `next`.
  void waiting_for(Tick next) { forcing_.waiting_for(next, wall_s()); }
  /// Whether the tick waited for may be released as it is, now.
  bool may_force() const { return forcing_.may_force(wall_s()); }

 private:
  TickForcing forcing_;
};

}  // namespace usar::lockstep::node
