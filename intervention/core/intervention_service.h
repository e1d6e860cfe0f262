#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "intervention/core/alert_manager.h"
#include "intervention/core/attention.h"
#include "intervention/core/intervention_config.h"
#include "intervention/core/journal.h"
#include "intervention/core/perception_memory.h"
#include "intervention/core/recogniser.h"

namespace usar::intervention {

// The intervention service without its transport: decoded inputs in, alerts,
// attention states and command replies out. The DDS node converts each
// message into one of these inputs and publishes the outputs; tests drive it
// directly.

/// A robot's sensor frame (only what recognisers use).
struct FrameInput {
  std::string robot_id;
  Tick tick = 0;
  SimTime stamp;
  Pose2D pose;
  double linear = 0.0;
  double angular = 0.0;
  std::vector<std::uint32_t> fiducials;
};

/// The perception cycle a frame opens (its command, if one comes, is added later).
MemoryCycle memory_cycle(const FrameInput& in);

/// A velocity command a controller sent.
struct CommandInput {
  std::string robot_id;
  Tick tick = 0;  ///< the sensor tick it answers
  Velocity velocity;
};

/// A controller's status.
struct StatusInput {
  std::string robot_id;
  std::string writer;  ///< identity of the DDS writer that published it
  Tick tick = 0;
  SimTime stamp;
  ControlMode mode = ControlMode::kUnknown;
  double operator_input_age = -1.0;  ///< s; < 0 = never
};

/// A controller's status as the service takes it; `writer` identifies the DDS writer that published it.
StatusInput status_input(const RobotStatus& s, std::string writer);

/// DDS liveliness of a status writer changed.
struct WriterLivelinessInput {
  std::string writer;
  bool alive = false;
};

/// The simulation's actuator state of a robot.
struct SimStateInput {
  std::string robot_id;
  Tick tick = 0;
  bool safe_stopped = false;
  std::string stop_reason;
  Tick last_command_tick = 0;
};

/// A robot's objects of interest.
struct CandidatesInput {
  std::string robot_id;
  Tick tick = 0;
  std::vector<ObjectOfInterest> objects;
};

/// One victim registry entry (or its removal).
struct RegistryInput {
  std::uint32_t victim_id = 0;
  Vec2 position = Vec2::Zero();
  VictimLabel label = VictimLabel::kUnknown;
  bool removed = false;
  Tick decided = 0;            ///< the tick the bridge decided it at (lockstep: applied a fixed delay later)
  std::uint64_t sequence = 0;  ///< its writer's sequence number (lockstep: RegistryProgress_), 0 = unknown
};

/// A registry record as the service takes it (`decided` and `sequence` are the node's to fill).
RegistryInput registry_input(const RegistryRecord& r);

struct ClockInput {
  Tick tick = 0;
  SimTime stamp;
  double tick_period_s = 0.1;
  bool lockstep = false;  ///< the clock is in lockstep (the sim waits for every controller)
};

struct FleetInput {
  std::string controlled_robot;
};

enum class AlertAction { kAcknowledge, kResolve, kUnknown };

/// An operator's acknowledge / resolve, forwarded by the HMI bridge.
struct AlertCommandInput {
  std::string command_id;
  std::string operator_id;
  std::uint64_t alert_id = 0;
  AlertAction action = AlertAction::kUnknown;
  std::string note;
};

/// Any one input, as the node queues them.
using Input = std::variant<FrameInput, CommandInput, StatusInput, WriterLivelinessInput, SimStateInput,
                           CandidatesInput, RegistryInput, ClockInput, FleetInput, AlertCommandInput>;

/// The answer to one AlertCommandInput (exactly one per command).
struct CommandReplyOutput {
  std::string command_id;
  std::string operator_id;
  std::string robot_id;
  bool accepted = false;
  std::string reason;
  SimTime stamp;
};

/// What one input changed, to publish in this order.
struct ServiceOutput {
  std::vector<Alert> alerts;            ///< alert snapshots to publish (keyed by id)
  std::vector<AlertEventKind> kinds;    ///< what happened to alerts[i]
  std::vector<std::uint64_t> retired;   ///< alert ids to unregister (left the retention window)
  std::vector<AttentionState> attention;
  std::vector<CommandReplyOutput> replies;
  std::vector<std::string> warnings;    ///< problems a person should see in the log

  bool empty() const { return alerts.empty() && retired.empty() && attention.empty() && replies.empty() && warnings.empty(); }
  void clear();
};

/// Runs the configured recognisers over every robot's perception memory once
/// per perception cycle, drives the alert lifecycle, journals every alert
/// event before it is published, and keeps per-robot attention states.
///
/// A robot's cycle for tick k is evaluated when its command for k arrives,
/// or, if none comes, when the frame of the next tick does; a change of its
/// controller's liveliness re-evaluates the current cycle at once (the same
/// cycle again, so hysteresis counts it once). Single-threaded.
class InterventionService {
 public:
  /// Throws std::invalid_argument if a recogniser is misconfigured. `journal`
  /// may be null (no journal); it must outlive the service.
  InterventionService(const InterventionConfig& cfg, AlertJournal* journal, double liveliness_lease_s = 1.0);

  /// Restores alerts from a replayed journal: open alerts keep their ids and
  /// times; all are published again (a restarted publisher has an empty history).
  void restore(const JournalReplay& replay, ServiceOutput& out);

  void on_frame(const FrameInput& in, ServiceOutput& out);
  void on_command(const CommandInput& in, ServiceOutput& out);
  void on_status(const StatusInput& in, ServiceOutput& out);
  void on_writer_liveliness(const WriterLivelinessInput& in, ServiceOutput& out);
  void on_sim_state(const SimStateInput& in, ServiceOutput& out);
  void on_candidates(const CandidatesInput& in, ServiceOutput& out);
  void on_registry(const RegistryInput& in, ServiceOutput& out);
  void on_clock(const ClockInput& in, ServiceOutput& out);
  void on_fleet(const FleetInput& in, ServiceOutput& out);
  void on_alert_command(const AlertCommandInput& in, ServiceOutput& out);

  /// Lockstep: the newest tick whose cycle has been evaluated for every robot known (so every
  /// alert event of ticks up to it is out); none until every known robot has evaluated one.
  std::optional<Tick> evaluated_through() const;

  const AlertManager& alerts() const { return alerts_; }
  const PerceptionMemory* memory(const std::string& robot_id) const;
  const SharedKnowledge& shared() const { return shared_; }
  /// The configured, enabled recognisers, in evaluation order.
  std::vector<std::string> recogniser_names() const;
  std::size_t memory_depth() const { return depth_; }
  /// Journal appends that failed (the alerts were still published).
  std::uint64_t journal_failures() const { return journal_failures_; }
  /// Compactions of the journal while running (past `journal_compact_kib`).
  std::uint64_t journal_compactions() const { return journal_compactions_; }

 private:
  struct Configured {
    RecogniserConfig config;
    RecogniserEffect effect = RecogniserEffect::kRaise;
    std::unique_ptr<Recogniser> recogniser;
  };
  struct Robot {
    PerceptionMemory memory;
    bool newest_evaluated = false;
    std::optional<CommandInput> pending;  ///< a command that arrived before its frame
    bool published_attention = false;
    AttentionState attention;
  };

  Robot& robot(const std::string& id);
  void evaluate(Robot& r, ServiceOutput& out);
  void emit(std::vector<AlertEvent>& events, ServiceOutput& out);
  void update_attention(Robot& r, ServiceOutput& out);
  /// Compacts the journal once it is past its threshold (keeping what a restart needs).
  void compact_journal_if_due(ServiceOutput& out);

  InterventionConfig cfg_;
  AlertJournal* journal_;
  std::size_t depth_;
  std::vector<Configured> recognisers_;
  AlertManager alerts_;
  SharedKnowledge shared_;
  std::map<std::string, Robot> robots_;
  std::map<std::string, std::set<std::string>> writer_robots_;  ///< status writer -> robots it serves
  std::uint64_t journal_failures_ = 0;
  std::uint64_t journal_compactions_ = 0;
  std::uint64_t compact_at_bytes_ = 0;  ///< the next compaction's threshold
  /// The newest alert of each (robot, recogniser), also once retired: a
  /// compacted journal keeps it (journal_keep_set), as a replayed one would.
  std::map<std::pair<std::string, std::string>, Alert> newest_of_track_;
};

}  // namespace usar::intervention
