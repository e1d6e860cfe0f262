#pragma once

#include <usar_idl/simPubSubTypes.h>
#include <usar_idl/victimsPubSubTypes.h>

#include <memory>
#include <string>

#include "common/core/sim_time.h"
#include "common/dds/endpoint.h"
#include "common/lockstep/node/progress_topics.h"
#include "common/lockstep/progress_gate.h"
#include "common/lockstep/tick_delay.h"
#include "robot_controller/core/registry_wait.h"
#include "robot_controller/node/hosted_robot.h"
#include "robot_controller/node/wake.h"
#include "system/profile/profile.h"

namespace usar::controller {

/// The controller node's shared inputs: the arena (WorldInfo), the bridge's victim registry and,
/// in lockstep, the bridge's registry progress. In lockstep each registry entry applies
/// lockstep::kRegistryDelayTicks after the tick the bridge decided it at, not on arrival, so every
/// run of a trial sees it at the same tick. Taken from the control thread only.
class RegistrySync {
 public:
  RegistrySync(dds::Participant& participant, Wake& wake, const Profile& profile, HostedRobots& robots);

  /// Takes every arena, registry record and progress report that arrived (in real time the
  /// records apply now; in lockstep they wait in the delay).
  void drain();
  /// Lockstep: waits until every registry entry due at tick `t` is here (within the budget).
  void await(Tick t);
  /// Lockstep: applies the registry entries due at tick `t`, for every hosted robot.
  void apply_due(Tick t);
  /// A new simulation run: nothing delayed or awaited carries over.
  void new_run();
  /// Whether the bridge's registry progress writer has matched (the lockstep start waits for it).
  bool bridge_here() const { return progress_reader_->matched() > 0; }
  /// " (waited for ... at N tick(s), M timed out)", or empty if no tick waited.
  std::string wait_summary() const;

 private:
  void log_timeout(Tick t, Tick needed, bool give_up) const;

  Wake& wake_;
  const Profile& profile_;
  HostedRobots& robots_;
  const bool lockstep_;
  lockstep::TickDelay<RegistryEntry> delay_{lockstep::kRegistryDelayTicks};
  lockstep::ProgressGate gate_;  ///< what has arrived of the bridge's registry decisions
  RegistryWaitBudget budget_;
  usar_msgs::msg::dds_::WorldInfo_ world_msg_;
  usar_msgs::msg::dds_::VictimRecord_ registry_msg_;
  std::unique_ptr<dds::Reader<usar_msgs::msg::dds_::WorldInfo_PubSubType>> world_reader_;
  std::unique_ptr<dds::Reader<usar_msgs::msg::dds_::VictimRecord_PubSubType>> registry_reader_;
  std::unique_ptr<lockstep::node::RegistryProgressReader> progress_reader_;
};

}  // namespace usar::controller
