#pragma once

#include <usar_idl/victimsPubSubTypes.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/dds/endpoint.h"
#include "common/lockstep/node/progress_topics.h"
#include "common/lockstep/tick_order.h"
#include "hmi_bridge/core/fleet_knowledge.h"
#include "hmi_bridge/core/foxglove/viz.h"
#include "hmi_bridge/core/victim_registry.h"
#include "hmi_bridge/node/console_server.h"
#include "system/profile/profile.h"

namespace usar::bridge {

/// What one batch of candidates changed, as it stood right after that batch: the records, and in
/// lockstep the registry's progress then. Published later (after the journal write), a later
/// batch of the same round must not show in it, or what a reader of the registry sees at a tick
/// would depend on how the command thread batched its rounds.
struct RegistryChanges {
  std::vector<VictimRecord> records;
  bool progress = false;  ///< lockstep: progress is due (something was released), through `through`
  Tick through = 0;
};

/// The fleet's victim registry and its publication (rt/usar/victims/registry; in lockstep the
/// robots' candidates in (tick, robot) order, and the registry's progress). Not thread-safe,
/// and takes no lock: CommandPath owns it and calls it under its own lock.
class RegistryPublisher {
 public:
  RegistryPublisher(const Profile& profile, dds::Participant& participant, ConsoleServer& console);

  VictimRegistry& registry() { return registry_; }
  /// Lockstep: from now on the registry's progress is published (after the candidates reader exists).
  void start_progress(std::unique_ptr<lockstep::node::RegistryProgressWriter> writer) { progress_ = std::move(writer); }
  /// A robot's candidates of sim tick `tick`, received at `now`: merged into the registry. Returns
  /// the records that changed as they stand now, not yet published: the caller journals them
  /// first (write-ahead: a record anyone saw is one a restart restores), then calls publish_changes().
  RegistryChanges on_candidates(const std::string& robot, Tick tick, std::vector<Candidate> candidates, SimTime now);
  /// Publishes `changes`'s records, notes them in `knowledge`, and in lockstep then the
  /// registry's progress as it was with them.
  void publish_changes(const RegistryChanges& changes, FleetKnowledge& knowledge);
  /// Publishes record `id` (it changed) and notes its label in `knowledge`.
  void publish_victim(std::uint32_t id, FleetKnowledge& knowledge);
  /// Lockstep, after the records it covers: the controllers (and the trials' operator) wait for
  /// both before using a tick's entries. `again`: the same tick, with records added to it since
  /// (an operator's label, decided at the released tick).
  void publish_progress(bool again);
  /// When an operator's action is decided, with the sim clock at `now`. In lockstep the trials'
  /// operator acts while the sim waits for it at a tick, so nothing of a later tick has been
  /// released: the registry's released tick, not this bridge's clock (which the sim's clock
  /// samples reach at their own time), so every run stamps the action alike.
  SimTime decision_time(SimTime now) const;
  bool lockstep() const { return order_.has_value(); }
  /// The records, for the Foxglove scene.
  std::vector<foxglove::VictimViz> viz() const;

 private:
  void warn_stale_release();
  void publish_record(const VictimRecord& r, FleetKnowledge& knowledge);

  const Profile& profile_;
  ConsoleServer& console_;
  dds::Writer<usar_msgs::msg::dds_::VictimRecord_PubSubType> writer_;
  std::unique_ptr<lockstep::node::RegistryProgressWriter> progress_;
  VictimRegistry registry_;
  std::optional<lockstep::TickOrdered<std::vector<Candidate>>> order_;  ///< lockstep only
  std::uint64_t sequence_ = 0;  ///< RTPS sequence number of the newest record
  std::uint64_t stale_releases_logged_ = 0;
};

}  // namespace usar::bridge
