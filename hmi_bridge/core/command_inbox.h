#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "common/core/sim_time.h"
#include "hmi_bridge/core/commands.h"
#include "hmi_bridge/core/fleet_knowledge.h"
#include "hmi_bridge/core/operator_intake.h"
#include "hmi_bridge/core/route_gate.h"
#include "hmi_bridge/core/victim_registry.h"

namespace usar::bridge {

/// The world's size and robots (rt/usar/world_info).
struct WorldUpdate {
  double width = 0.0, height = 0.0;  ///< m
  std::vector<std::string> robots;
};
/// An alert the intervention service retired (its instance disposed).
struct AlertGone {
  std::uint64_t id = 0;
};
/// A robot's victim candidates of `tick`, received at the bridge's sim time `received`.
struct CandidateBatch {
  std::string robot;
  Tick tick = 0;
  std::vector<Candidate> candidates;
  SimTime received{};
};
/// What the bridge learns from the fleet and decides commands with (FleetKnowledge, the victim
/// registry): applied by the command thread, in arrival order, before the round's commands.
using KnowledgeUpdate = std::variant<WorldUpdate, AlertKnowledge, AlertGone, RobotKnowledge, CandidateBatch>;

/// Everything the threads that deliver samples (Fast DDS's, the WebSocket's) hand to the bridge's
/// command thread, and nothing else they touch (issue 21, item 7): operator commands (through the
/// OperatorIntake: rate limit, a queue per operator), the controllers' verdicts and which
/// participant publishes each robot's status. Its one lock is a leaf held only to queue or to take
/// a round, never while a round is decided, journaled (fdatasync) or sent, so a delivering thread
/// never waits for a round. Thread-safe.
class CommandInbox {
 public:
  using Clock = std::chrono::steady_clock;

  /// What the command thread takes in one go: knowledge, statuses (they can release held
  /// forwards), verdicts, then one message of each waiting operator (OperatorIntake::round()).
  struct Round {
    std::vector<KnowledgeUpdate> knowledge;                        ///< in arrival order
    std::vector<std::pair<std::string, ParticipantKey>> statuses;  ///< robot, publisher: new ones only
    std::vector<Reply> verdicts;                                   ///< in arrival order
    std::vector<IntakeItem> items;
    std::map<std::string, std::uint64_t> silent;  ///< refused without a reply, by operator
  };

  explicit CommandInbox(const OperatorIntake::Options& o) : intake_(o) {}

  /// A DDS operator command of `operator_id`: the rate limit first; `decode()` (returning the
  /// OperatorCommand or the MalformedCommand) is called, outside the lock, only for a message that
  /// is not refused silently, so a flood's refused samples are never converted or validated.
  template <class Decode>
  void offer(const std::string& operator_id, Decode&& decode) {
    OperatorIntake::Admission a;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const bool had_work = has_work();
      a = intake_.admit(operator_id, Clock::now());
      if (a.outcome == OperatorIntake::Outcome::kRefusedSilently) {
        if (!had_work) work_.notify_one();  // only to count it; not once per refusal
        return;
      }
    }
    queue(IntakeItem{decode(), 0, std::move(a.refusal)});
  }
  /// A decoded message (WebSocket, ROS 2, malformed): the rate limit, then its operator's queue.
  void push(IntakeItem item);
  /// A message offer() admitted, or one it refused with a reply.
  void queue(IntakeItem item);
  /// A robot's or the intervention service's verdict on a forwarded command (never dropped).
  void verdict(const Reply& r);
  /// A status sample of `robot_id` written by participant `publisher`: queued only when the
  /// publisher is not the one this robot's previous status came from (a robot's first status, a
  /// restarted controller), so the 10-Hz samples of a running fleet cost one map lookup.
  void status(const std::string& robot_id, const ParticipantKey& publisher);
  /// Something the fleet told the bridge (never dropped).
  void learn(KnowledgeUpdate u);

  /// Waits for work and takes it; nullopt once stop() was called (what is still queued is dropped).
  std::optional<Round> next();
  /// Wakes next() for good.
  void stop();

  /// Statuses, verdicts and messages waiting (refusals to answer included; silent ones not).
  std::size_t waiting() const;

 private:
  bool has_work() const { return !knowledge_.empty() || !statuses_.empty() || !verdicts_.empty() || intake_.has_work(); }

  mutable std::mutex mutex_;  ///< guards the members below; a leaf lock
  std::condition_variable work_;
  OperatorIntake intake_;
  std::vector<Reply> verdicts_;
  std::vector<KnowledgeUpdate> knowledge_;
  std::vector<std::pair<std::string, ParticipantKey>> statuses_;
  std::map<std::string, ParticipantKey> status_publisher_;  ///< robot -> publisher of its latest queued status
  bool stop_ = false;
};

}  // namespace usar::bridge
