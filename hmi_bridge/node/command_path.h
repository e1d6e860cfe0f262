#pragma once

#include <usar_idl/operatorPubSubTypes.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "common/dds/endpoint.h"
#include "hmi_bridge/core/bridge_journal.h"
#include "hmi_bridge/core/command_gateway.h"
#include "hmi_bridge/core/command_inbox.h"
#include "hmi_bridge/core/fleet_knowledge.h"
#include "hmi_bridge/core/operator_intake.h"
#include "hmi_bridge/core/periodic_schedule.h"
#include "hmi_bridge/node/console_server.h"
#include "hmi_bridge/node/registry_publisher.h"
#include "hmi_bridge/node/sim_clock.h"
#include "system/profile/profile.h"

namespace usar::bridge {

/// The operator commands' path through the bridge: every command, from DDS or a WebSocket
/// client, goes to the OperatorIntake (the per-operator rate limit and queues), and the command
/// thread feeds the CommandGateway from it in rounds, one command of each waiting operator per
/// round, and carries out what it returned (forward to a robot or the intervention service,
/// publish a victim record, reply, count), journaling each round once before its actions go out.
/// The threads that deliver commands, verdicts, statuses and fleet knowledge (DDS, WebSocket) only
/// queue them (CommandInbox): one operator's flood, and the journal's fdatasync, never hold up
/// another operator's command, a verdict or a status sample on them. It owns what the gateway decides with: the fleet knowledge (alerts, behaviours,
/// victims) and the victim registry. Thread-safe: the CommandInbox (its own leaf lock) holds what
/// waits for the command thread (commands, verdicts, status publishers); `mutex_` guards the rest and is held while the actions go out
/// (so replies leave in the gateway's order); under it only leaf locks are taken (SimClock,
/// ConsoleServer) and no other class of the bridge is called.
class CommandPath {
 public:
  using Clock = std::chrono::steady_clock;

  CommandPath(const Profile& profile, dds::Participant& participant, const SimClock& clock, ConsoleServer& console);
  /// Stops the command thread (what is still queued is dropped: the bridge is going down).
  ~CommandPath();
  CommandPath(const CommandPath&) = delete;
  CommandPath& operator=(const CommandPath&) = delete;

  /// A decoded operator command from WebSocket `ws_client` (0: DDS): queued for the command thread.
  void handle(const OperatorCommand& c, std::uint64_t ws_client);
  /// A DDS operator command of `operator_id`: the rate limit first; `decode()` (returning the
  /// OperatorCommand or the MalformedCommand) is called only for a message that is not refused
  /// silently, so a flood's refused samples are never converted or validated.
  template <class Decode>
  void offer(const std::string& operator_id, Decode&& decode) {
    inbox_.offer(operator_id, std::forward<Decode>(decode));
  }
  /// A command that did not decode: still exactly one reply (queued as a command).
  void malformed(const CommandHeader& h, const std::string& why);
  /// A robot's or the intervention service's verdict on a forwarded command (queued; never dropped).
  void verdict(const Reply& r);
  /// A client message refused before it became a command: counted as a rejection of `operator_id`.
  void refuse_message(const std::string& operator_id);
  /// The robot `operator_id` selected last, else the controlled robot.
  std::string selected_by(const std::string& operator_id) const;
  std::string controlled_robot() const;
  std::size_t max_command_bytes() const;
  /// A number for the id of a command the bridge makes itself (ROS 2 and Foxglove panels).
  std::uint64_t next_command_number() { return ++command_counter_; }

  // What the gateway decides with (DDS threads): queued in the CommandInbox, applied by the
  // command thread before its next round's commands; none of these waits for a round.
  /// A status sample of `robot_id` written by participant `publisher`: the robot is known and
  /// its controller is that participant (a held forward to it may go now). Queued for the command
  /// thread (CommandInbox::status): never waits for a round.
  void robot_status(const std::string& robot_id, const ParticipantKey& publisher);
  /// The launcher's state of a process (rt/usar/launch/services): its `role`, the `robots` it
  /// hosts, whether it runs. A forward to one that does not is not waited for past the reply timeout.
  void service_state(const std::string& role, const std::vector<std::string>& robots, bool running);
  void set_world(double width, double height, const std::vector<std::string>& robots);
  void set_alert(AlertKnowledge a);
  void forget_alert(std::uint64_t id);
  void set_behaviours(RobotKnowledge k);
  void on_candidates(const std::string& robot, Tick tick, std::vector<Candidate> candidates);
  /// Lockstep: publish the registry's progress from now on (call after the candidates reader exists).
  void start_progress(dds::Participant& participant);

  /// What the periodic publishers need of this, taken in one go.
  struct Snapshot {
    SimClock::Now clock;
    std::string controlled_robot;
    std::vector<InteractionCounter::Snapshot> counts;  ///< changed counts, if due (not in lockstep)
    bool scene = false;                                ///< the scene is due and someone watches it
    std::vector<foxglove::VictimViz> victims;          ///< the registry, for the scene
  };
  /// The periodic thread: replies to the forwarded commands whose verdict did not come by `now`
  /// (wall time; every pass of the periodic loop, also while a lockstep sim is held).
  void expire(Clock::time_point now);
  /// The periodic thread: what one iteration of the periodic work publishes.
  Snapshot periodic(const PeriodicWork& work);
  /// Publishes interaction counts stamped `t` (no lock: the writer is thread-safe).
  void publish_counts(const std::vector<InteractionCounter::Snapshot>& counts, SimTime t);

 private:
  void run();  // the command thread
  // Applies one update (caller holds mutex_); a candidate batch adds what it changed, as it stood
  // after that batch, to `found` (published in order after the round's journal write).
  void learn(KnowledgeUpdate& k, std::vector<RegistryChanges>& found);
  void execute(const GatewayActions& actions, SimClock::Now clock);  // caller holds mutex_
  void forward(const ForwardAction& f);
  void send_reply(const ReplyAction& a, SimClock::Now clock);  // caller holds mutex_
  void journal_changes();  // caller holds mutex_: write-ahead, before anything it covers goes out
  /// A controller-command writer matched or lost a reader (a DDS thread, in the writer's
  /// publication-matched callback; takes mutex_).
  void route_matched(Route route, const eprosima::fastdds::dds::PublicationMatchedStatus& s);
  template <class PubSubT>
  std::unique_ptr<dds::Writer<PubSubT>> route_writer(dds::Participant& participant, std::string_view topic, Route route);

  const SimClock& clock_;
  ConsoleServer& console_;
  dds::Writer<usar_msgs::msg::dds_::CommandReply_PubSubType> reply_writer_;
  dds::Writer<usar_msgs::msg::dds_::InteractionCounts_PubSubType> interaction_writer_;
  std::atomic<std::uint64_t> command_counter_{0};

  mutable std::mutex mutex_;  ///< guards everything below
  FleetKnowledge knowledge_;
  CommandGateway gateway_;
  RegistryPublisher registry_;
  std::unique_ptr<BridgeJournal> journal_;  ///< registry, counts, command ids (hmi.journal_path)
  std::uint64_t published_counts_version_ = 0;

  // The forwards' writers (controller commands, the intervention service's), created last (their match events go to gateway_) and
  // destroyed before the members their match events use (the command thread is joined first).
  std::unique_ptr<dds::Writer<usar_msgs::msg::dds_::JoystickCommand_PubSubType>> fwd_joystick_;
  std::unique_ptr<dds::Writer<usar_msgs::msg::dds_::WaypointCommand_PubSubType>> fwd_waypoints_;
  std::unique_ptr<dds::Writer<usar_msgs::msg::dds_::BehaviourCommand_PubSubType>> fwd_behaviour_;
  std::unique_ptr<dds::Writer<usar_msgs::msg::dds_::ModeCommand_PubSubType>> fwd_mode_;
  std::unique_ptr<dds::Writer<usar_msgs::msg::dds_::EmergencyStop_PubSubType>> fwd_estop_;
  std::unique_ptr<dds::Writer<usar_msgs::msg::dds_::AlertCommand_PubSubType>> fwd_alert_;  ///< Route::kIntervention

  CommandInbox inbox_;  ///< what the delivering threads hand the command thread (its own leaf lock)
  std::thread worker_;  ///< last: starts once everything above exists
};

}  // namespace usar::bridge
