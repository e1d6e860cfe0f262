#include "robot_controller/node/command_drain.h"

#include "common/dds/command_convert.h"
#include "robot_controller/config/behaviour_yaml.h"
#include "robot_controller/node/controller_convert.h"

namespace usar::controller {

namespace msg = usar_msgs::msg::dds_;

template <class PubSubT>
std::unique_ptr<dds::Reader<PubSubT>> CommandDrain::reader(dds::Participant& participant, std::string_view topic) {
  typename dds::Reader<PubSubT>::Options o;
  o.on_data_ready = [this] { wake_.notify(); };
  return std::make_unique<dds::Reader<PubSubT>>(participant, topic, o);
}

CommandDrain::CommandDrain(dds::Participant& participant, Wake& wake, HostedRobots& robots, ControllerOutputs& outputs,
                           StateFiles& state_files)
    : wake_(wake),
      robots_(robots),
      outputs_(outputs),
      state_files_(state_files),
      estop_reader_(reader<msg::EmergencyStop_PubSubType>(participant, dds::topic::kRobotEstop)),
      joystick_reader_(reader<msg::JoystickCommand_PubSubType>(participant, dds::topic::kRobotJoystick)),
      waypoint_reader_(reader<msg::WaypointCommand_PubSubType>(participant, dds::topic::kRobotWaypoints)),
      behaviour_reader_(reader<msg::BehaviourCommand_PubSubType>(participant, dds::topic::kRobotBehaviour)),
      mode_reader_(reader<msg::ModeCommand_PubSubType>(participant, dds::topic::kRobotMode)) {}

// Runs `apply` for the command's robot (or, for "*", every hosted robot when
// `all_allowed`), replying once per robot.
template <class Apply>
void CommandDrain::dispatch(const std::string& robot_id, const std::string& command_id,
                            const std::string& operator_id, const char* kind, bool all_allowed, Apply apply) {
  if (robot_id == "*") {
    if (!all_allowed) {
      outputs_.send_reply(command_id, operator_id, kind, robot_id,
                          CommandResult::refused(std::string("robot_id '*' (all robots) is only allowed for emergency "
                                                             "stops, not ") +
                                                 kind + " commands"),
                          SimTime{});
      return;
    }
    for (auto& r : robots_) apply_and_answer(*r, command_id, operator_id, kind, apply);
    return;
  }
  HostedRobot* r = robots_.find(robot_id);
  if (r == nullptr) return;
  apply_and_answer(*r, command_id, operator_id, kind, apply);
}

template <class Apply>
void CommandDrain::apply_and_answer(HostedRobot& r, const std::string& command_id, const std::string& operator_id,
                                    const char* kind, Apply& apply) {
  const std::uint64_t before = r.core->operator_revision();
  CommandResult result = apply(r);
  const std::uint64_t after = r.core->operator_revision();
  if (after != before) state_files_.save_changed(r);  // to the writer thread now, not after the ticks
  auto now = held_.offer(HeldReply{command_id, operator_id, kind, r.id, std::move(result), r.last_stamp, after},
                         after != before, state_files_.settled_revision(r.id));
  if (now) outputs_.send_reply(now->command_id, now->operator_id, kind, now->robot_id, now->result, now->stamp);
}

void CommandDrain::release_settled() {
  if (held_.size() == 0) return;
  for (const HeldReply& h : held_.release([this](const std::string& id) { return state_files_.settled_revision(id); }))
    outputs_.send_reply(h.command_id, h.operator_id, h.kind.c_str(), h.robot_id, h.result, h.stamp);
}

void CommandDrain::drain() {
  dds::Reader<msg::EmergencyStop_PubSubType>::Info info;
  while (estop_reader_->take_next(estop_msg_, info)) {
    const auto& m = estop_msg_;
    dispatch(m.robot_id(), m.command_id(), m.operator_id(), "estop", true, [&](HostedRobot& r) {
      if (m.action() != msg::STOP_ENGAGE && m.action() != msg::STOP_RELEASE)
        return CommandResult::refused("unknown emergency-stop action " +
                                      std::to_string(static_cast<std::uint32_t>(m.action())) +
                                      " (allowed: STOP_ENGAGE, STOP_RELEASE)");
      return r.core->emergency_stop(m.action() == msg::STOP_ENGAGE, m.operator_id(), m.command_id(), r.last_stamp);
    });
  }
  while (mode_reader_->take_next(mode_msg_, info)) {
    const auto& m = mode_msg_;
    dispatch(m.robot_id(), m.command_id(), m.operator_id(), "mode", false, [&](HostedRobot& r) {
      auto in = dds::from_msg(m);
      if (!in)
        return CommandResult::refused("unknown mode action " + std::to_string(static_cast<std::uint32_t>(m.action())) +
                                      " (allowed: MODE_ACTION_SET_MODE, MODE_ACTION_SET_WEIGHT, MODE_ACTION_SET_OVERRIDE)");
      return r.core->mode(*in, r.last_stamp);
    });
  }
  while (joystick_reader_->take_next(joystick_msg_, info)) {
    const auto& m = joystick_msg_;
    dispatch(m.robot_id(), m.command_id(), m.operator_id(), "joystick", false,
             [&](HostedRobot& r) { return r.core->joystick(dds::from_msg(m), r.last_stamp); });
  }
  while (waypoint_reader_->take_next(waypoint_msg_, info)) {
    const auto& m = waypoint_msg_;
    dispatch(m.robot_id(), m.command_id(), m.operator_id(), "waypoint", false, [&](HostedRobot& r) {
      auto in = dds::from_msg(m);
      if (!in)
        return CommandResult::refused("unknown waypoint action " +
                                      std::to_string(static_cast<std::uint32_t>(m.action())) +
                                      " (allowed: WAYPOINT_ADD, WAYPOINT_CLEAR, WAYPOINT_SET_GAIN)");
      return r.core->waypoints(*in, r.last_stamp);
    });
  }
  while (behaviour_reader_->take_next(behaviour_msg_, info)) {
    const auto& m = behaviour_msg_;
    dispatch(m.robot_id(), m.command_id(), m.operator_id(), "behaviour", false, [&](HostedRobot& r) {
      CommandResult res = apply_behaviour(r, m);
      if (res.accepted) outputs_.publish_behaviours(r);
      return res;
    });
  }
}

CommandResult CommandDrain::apply_behaviour(HostedRobot& r, const msg::BehaviourCommand_& m) {
  auto request = dds::from_msg(m);
  if (!request)
    return CommandResult::refused("unknown behaviour action " + std::to_string(static_cast<std::uint32_t>(m.action())));
  BehaviourInput in;
  static_cast<BehaviourRequest&>(in) = std::move(*request);
  if (in.action == BehaviourAction::kLoad) {
    const ParsedBehaviours parsed = parse_behaviour_set(in.document, "BEHAVIOUR_LOAD document");
    if (!parsed.ok) return CommandResult::refused(parsed.error);
    in.has_document = true;
    in.behaviours = parsed.behaviours;
    in.active = parsed.active;
  } else if (in.action == BehaviourAction::kAdd && !in.document.empty()) {
    const ParsedBehaviours parsed = parse_behaviour(in.document, in.behaviour, "BEHAVIOUR_ADD document");
    if (!parsed.ok) return CommandResult::refused(parsed.error);
    in.has_document = true;
    in.behaviours = parsed.behaviours;
  }
  CommandResult res = r.core->behaviour(in, r.last_stamp);
  if (res.accepted && in.action == BehaviourAction::kSave)
    res.detail = behaviour_set_to_yaml(r.core->behaviours().active_name(), r.core->behaviour_configs());
  return res;
}

}  // namespace usar::controller
