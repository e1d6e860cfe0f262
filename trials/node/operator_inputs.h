#pragma once

#include <usar_idl/alertsPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/fleetPubSubTypes.h>
#include <usar_idl/mapPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>
#include <usar_idl/sensorsPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>
#include <usar_idl/victimsPubSubTypes.h>

#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "common/dds/endpoint.h"
#include "common/lockstep/node/progress_topics.h"
#include "trials/core/operator_console.h"

namespace usar::trials {

/// The simulated operator's eyes: the DDS readers of every topic the operator console shows
/// (the clock, the world's public description, robot status, the fleet state, the alerts, the
/// victim registry, the map, the camera, the replies to this operator's commands; in lockstep
/// also the registry's and the alerts' progress). Each callback (a DDS thread) converts its
/// sample once, feeds the OperatorConsole under one mutex and wakes the deciding loop. It
/// never reads ground truth (tests/integration/operator_truth_test.cpp).
class OperatorInputs {
 public:
  /// `lockstep`: the console's lockstep rates, or none in real time. Replies count only for
  /// `operator_id`.
  OperatorInputs(dds::Participant& p, std::optional<OperatorConsole::Lockstep> lockstep, std::string operator_id);

  /// Locks the console; hold it while calling console() or wait().
  std::unique_lock<std::mutex> lock() { return std::unique_lock<std::mutex>(mutex_); }
  /// The console (lock() held).
  OperatorConsole& console() { return console_; }
  /// Waits (with `lock` held) until a callback changed the console, or 20 ms passed.
  void wait(std::unique_lock<std::mutex>& lock);
  /// Real time: turns the vision panel to `robot`'s camera (re-keys the camera reader).
  /// False if the reader could not be re-keyed.
  bool watch_camera(const std::string& robot);

 private:
  using ClockReader = dds::Reader<usar_msgs::msg::dds_::SimClock_PubSubType>;
  using WorldReader = dds::Reader<usar_msgs::msg::dds_::WorldInfo_PubSubType>;
  using StatusReader = dds::Reader<usar_msgs::msg::dds_::RobotStatus_PubSubType>;
  using FleetReader = dds::Reader<usar_msgs::msg::dds_::FleetState_PubSubType>;
  using AlertReader = dds::Reader<usar_msgs::msg::dds_::Alert_PubSubType>;
  using VictimReader = dds::Reader<usar_msgs::msg::dds_::VictimRecord_PubSubType>;
  using MapReader = dds::Reader<usar_msgs::msg::dds_::MapUpdate_PubSubType>;
  using FrameReader = dds::Reader<usar_msgs::msg::dds_::SensorFrame_PubSubType>;
  using ReplyReader = dds::Reader<usar_msgs::msg::dds_::CommandReply_PubSubType>;

  /// A callback's change to the console, under its mutex, then a wake-up for the deciding loop.
  template <class F>
  void update(F&& change) {
    {
      std::lock_guard<std::mutex> guard(mutex_);
      change();
    }
    changed_.notify_all();
  }
  ClockReader::Options clock_options();
  WorldReader::Options world_options();
  StatusReader::Options status_options();
  FleetReader::Options fleet_options();
  AlertReader::Options alert_options();
  VictimReader::Options victim_options();
  MapReader::Options map_options();
  FrameReader::Options frame_options();
  ReplyReader::Options reply_options();
  std::unique_ptr<lockstep::node::RegistryProgressReader> registry_progress(dds::Participant& p);
  std::unique_ptr<lockstep::node::AlertProgressReader> alert_progress(dds::Participant& p);

  const bool lockstep_;
  const std::string operator_id_;
  std::mutex mutex_;
  std::condition_variable changed_;  ///< notified by every callback that changes the view
  OperatorConsole console_;
  // The readers last: destroyed first, so no callback outlives the console.
  ClockReader clock_r_;
  WorldReader world_r_;
  StatusReader status_r_;
  FleetReader fleet_r_;
  AlertReader alert_r_;
  VictimReader victim_r_;
  std::unique_ptr<lockstep::node::RegistryProgressReader> registry_progress_r_;  ///< lockstep only
  std::unique_ptr<lockstep::node::AlertProgressReader> alert_progress_r_;        ///< lockstep only
  MapReader map_r_;
  FrameReader frame_r_;
  ReplyReader reply_r_;
};

}  // namespace usar::trials
