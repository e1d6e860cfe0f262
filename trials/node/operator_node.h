#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "common/dds/participant.h"
#include "common/lockstep/tick_digest.h"
#include "common/lockstep/node/ready_topic.h"
#include "system/profile/profile.h"
#include "trials/core/operator_model.h"
#include "trials/core/operator_pacing.h"
#include "trials/core/operator_stats.h"
#include "trials/node/operator_commands.h"
#include "trials/node/operator_inputs.h"

namespace usar::trials {

/// usar_operator's node: the simulated operator (SimulatedOperator) at the console, through
/// DDS. It owns its participant, the console's readers (OperatorInputs) and the operator API's
/// writers (CommandSender), and in lockstep (sim.clock.lockstep_operators > 0) its ready
/// writer. The model is created once the world's robot list has arrived.
///
/// In real time it decides every decision_period_s of sim time on what the console shows.
/// In lockstep it decides at exactly every lockstep_operator_every_ticks-th tick, once its view
/// of that tick is complete (ViewCompleteness), sends its commands one at a time, each once
/// the last was answered (the bridge answers forwarded commands when the controller has applied
/// them), and then reports the tick ready; the sim starts the next tick only then.
class OperatorNode {
 public:
  /// Joins DDS with `profile`'s settings; throws std::runtime_error if an entity cannot be created.
  OperatorNode(const Profile& profile, OperatorProfile op);

  /// Decides and acts until stop(), a shutdown request or `duration_s` wall seconds (<= 0: no limit).
  void run(double duration_s);
  /// Makes run() return after its current step.
  void stop() { stopping_ = true; }
  /// What it did: commands sent, replies, and in lockstep what made the run not reproducible.
  OperatorStats stats(std::optional<SimTime> trial_end = std::nullopt);

 private:
  /// Real time: one look at the console every decision_period_s of sim time.
  void run_realtime(std::chrono::steady_clock::time_point start, double duration_s);
  /// Lockstep: one decision per decision tick, reported ready.
  void run_lockstep(std::chrono::steady_clock::time_point start, double duration_s);
  /// Lockstep: the decision of rounds_.tick(); false if a shutdown was requested meanwhile.
  bool decide_tick(std::unique_lock<std::mutex>& lock);
  /// Lockstep: waits for the whole view of rounds_.tick() or the lockstep timeout; true if complete.
  bool await_view(std::unique_lock<std::mutex>& lock);
  /// Lockstep: sends `commands` in order, each once the one before was answered (or timed out).
  void send_in_order(std::unique_lock<std::mutex>& lock, const std::vector<bridge::OperatorCommand>& commands);
  /// Creates the model once the world's robot list has arrived (lock held); false before.
  bool ensure_model();

  const OperatorProfile op_;
  const bool lockstep_;
  const double tick_s_;
  dds::Participant participant_;
  OperatorInputs inputs_;
  CommandSender commands_;
  std::unique_ptr<lockstep::node::ReadyWriter> ready_;  ///< lockstep only
  std::unique_ptr<SimulatedOperator> model_;
  DecisionTimer timer_;
  LockstepRounds rounds_;
  lockstep::DigestLog digest_;  ///< lockstep debugging (sim.clock.lockstep_digest_dir); off by default
  std::atomic<bool> stopping_{false};
};

}  // namespace usar::trials
