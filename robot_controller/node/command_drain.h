#pragma once

#include <usar_idl/operatorPubSubTypes.h>

#include <memory>
#include <string>

#include "common/dds/endpoint.h"
#include "robot_controller/core/commands.h"
#include "robot_controller/core/held_replies.h"
#include "robot_controller/node/controller_outputs.h"
#include "robot_controller/node/hosted_robot.h"
#include "robot_controller/node/state_file.h"
#include "robot_controller/node/wake.h"

namespace usar::controller {

/// The operator's commands to the hosted robots (rt/usar/robot/*, forwarded by the bridge):
/// taken between ticks on the control thread, converted once, applied to the robot's core and
/// answered once per robot. Commands for robots hosted elsewhere are left to their controller.
/// A reply to a command that changed the robot's operator state is sent once that state is on
/// disk (HeldReplies; the file is written off this thread by StateFiles).
class CommandDrain {
 public:
  CommandDrain(dds::Participant& participant, Wake& wake, HostedRobots& robots, ControllerOutputs& outputs,
               StateFiles& state_files);

  /// Applies every queued command, emergency stops first (they win over everything else queued).
  void drain();

  /// Sends the held replies whose state has reached the disk. Called by the loop on every wake
  /// (the state writer wakes it when a write finishes).
  void release_settled();

 private:
  template <class Apply>
  void dispatch(const std::string& robot_id, const std::string& command_id, const std::string& operator_id,
                const char* kind, bool all_allowed, Apply apply);
  CommandResult apply_behaviour(HostedRobot& r, const usar_msgs::msg::dds_::BehaviourCommand_& m);
  /// Applies `apply` to `r` and answers it: at once, or once its new state is on disk.
  template <class Apply>
  void apply_and_answer(HostedRobot& r, const std::string& command_id, const std::string& operator_id,
                        const char* kind, Apply& apply);

  template <class PubSubT>
  std::unique_ptr<dds::Reader<PubSubT>> reader(dds::Participant& participant, std::string_view topic);

  Wake& wake_;
  HostedRobots& robots_;
  ControllerOutputs& outputs_;
  StateFiles& state_files_;
  HeldReplies held_;
  std::unique_ptr<dds::Reader<usar_msgs::msg::dds_::EmergencyStop_PubSubType>> estop_reader_;
  std::unique_ptr<dds::Reader<usar_msgs::msg::dds_::JoystickCommand_PubSubType>> joystick_reader_;
  std::unique_ptr<dds::Reader<usar_msgs::msg::dds_::WaypointCommand_PubSubType>> waypoint_reader_;
  std::unique_ptr<dds::Reader<usar_msgs::msg::dds_::BehaviourCommand_PubSubType>> behaviour_reader_;
  std::unique_ptr<dds::Reader<usar_msgs::msg::dds_::ModeCommand_PubSubType>> mode_reader_;
  // Reused buffers.
  usar_msgs::msg::dds_::EmergencyStop_ estop_msg_;
  usar_msgs::msg::dds_::JoystickCommand_ joystick_msg_;
  usar_msgs::msg::dds_::WaypointCommand_ waypoint_msg_;
  usar_msgs::msg::dds_::BehaviourCommand_ behaviour_msg_;
  usar_msgs::msg::dds_::ModeCommand_ mode_msg_;
};

}  // namespace usar::controller
