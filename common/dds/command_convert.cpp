#include "common/dds/command_convert.h"

#include <cstdint>
#include <iterator>

#include "common/dds/convert.h"

namespace usar::dds {

namespace msg = usar_msgs::msg::dds_;

namespace {

// Index = the plain enum's value (the order operator.idl and common/core/operator_commands.h share).
constexpr msg::WaypointAction_ kWaypointActions[] = {msg::WAYPOINT_ADD, msg::WAYPOINT_CLEAR, msg::WAYPOINT_SET_GAIN};
constexpr msg::ModeAction_ kModeActions[] = {msg::MODE_ACTION_SET_MODE, msg::MODE_ACTION_SET_WEIGHT,
                                             msg::MODE_ACTION_SET_OVERRIDE};
constexpr msg::BehaviourAction_ kBehaviourActions[] = {
    msg::BEHAVIOUR_SWITCH,        msg::BEHAVIOUR_ADD,       msg::BEHAVIOUR_REMOVE, msg::BEHAVIOUR_ADD_SCHEMA,
    msg::BEHAVIOUR_REMOVE_SCHEMA, msg::BEHAVIOUR_SET_PARAM, msg::BEHAVIOUR_SAVE,   msg::BEHAVIOUR_LOAD};
// Index = ModeInput::mode (controller::Mode's order).
constexpr msg::Mode_ kModes[] = {msg::MODE_AUTONOMOUS, msg::MODE_TELEOPERATED, msg::MODE_WEIGHTED,
                                 msg::MODE_BEHAVIOUR_SWITCHING, msg::MODE_BEHAVIOUR_WEIGHTING};

}  // namespace

JoystickInput from_msg(const msg::JoystickCommand_& m) { return {m.forward(), m.left(), m.released()}; }

std::optional<WaypointInput> from_msg(const msg::WaypointCommand_& m) {
  WaypointInput w;
  switch (m.action()) {
    case msg::WAYPOINT_ADD: w.action = WaypointAction::kAdd; break;
    case msg::WAYPOINT_CLEAR: w.action = WaypointAction::kClear; break;
    case msg::WAYPOINT_SET_GAIN: w.action = WaypointAction::kSetGain; break;
    default: return std::nullopt;
  }
  w.points.reserve(m.points().size());
  for (const auto& p : m.points()) w.points.push_back(from_msg(p));
  w.gain = m.gain();
  return w;
}

std::optional<ModeInput> from_msg(const msg::ModeCommand_& m) {
  ModeInput in;
  switch (m.action()) {
    case msg::MODE_ACTION_SET_MODE: in.action = ModeAction::kSetMode; break;
    case msg::MODE_ACTION_SET_WEIGHT: in.action = ModeAction::kSetWeight; break;
    case msg::MODE_ACTION_SET_OVERRIDE: in.action = ModeAction::kSetOverride; break;
    default: return std::nullopt;
  }
  // The wire value as received; a known one by its place in kModes.
  const auto raw = static_cast<std::uint32_t>(m.mode());
  in.mode = raw > 1000000u ? -1 : static_cast<int>(raw);
  for (int i = 0; i < static_cast<int>(std::size(kModes)); ++i)
    if (m.mode() == kModes[i]) in.mode = i;
  in.autonomy_weight = m.autonomy_weight();
  in.override_on = m.override_on();
  return in;
}

std::optional<BehaviourRequest> from_msg(const msg::BehaviourCommand_& m) {
  BehaviourRequest b;
  using A = BehaviourAction;
  switch (m.action()) {
    case msg::BEHAVIOUR_SWITCH: b.action = A::kSwitch; break;
    case msg::BEHAVIOUR_ADD: b.action = A::kAdd; break;
    case msg::BEHAVIOUR_REMOVE: b.action = A::kRemove; break;
    case msg::BEHAVIOUR_ADD_SCHEMA: b.action = A::kAddSchema; break;
    case msg::BEHAVIOUR_REMOVE_SCHEMA: b.action = A::kRemoveSchema; break;
    case msg::BEHAVIOUR_SET_PARAM: b.action = A::kSetParam; break;
    case msg::BEHAVIOUR_SAVE: b.action = A::kSave; break;
    case msg::BEHAVIOUR_LOAD: b.action = A::kLoad; break;
    default: return std::nullopt;
  }
  b.behaviour = m.behaviour();
  b.schema = m.schema();
  b.schema_type = m.schema_type();
  b.param = m.param();
  b.value = m.value();
  b.document = m.document();
  return b;
}

msg::JoystickCommand_ to_msg(const JoystickInput& c) {
  msg::JoystickCommand_ m;
  m.forward(c.forward);
  m.left(c.left);
  m.released(c.released);
  return m;
}

msg::WaypointCommand_ to_msg(const WaypointInput& c) {
  msg::WaypointCommand_ m;
  m.action(kWaypointActions[static_cast<int>(c.action)]);
  for (const auto& p : c.points) m.points().push_back(to_point(p));
  m.gain(c.gain);
  return m;
}

msg::ModeCommand_ to_msg(const ModeInput& c) {
  msg::ModeCommand_ m;
  m.action(kModeActions[static_cast<int>(c.action)]);
  m.mode(kModes[c.mode]);
  m.autonomy_weight(c.autonomy_weight);
  m.override_on(c.override_on);
  return m;
}

msg::BehaviourCommand_ to_msg(const BehaviourRequest& c) {
  msg::BehaviourCommand_ m;
  m.action(kBehaviourActions[static_cast<int>(c.action)]);
  m.behaviour(c.behaviour);
  m.schema(c.schema);
  m.schema_type(c.schema_type);
  m.param(c.param);
  m.value(c.value);
  m.document(c.document);
  return m;
}

}  // namespace usar::dds
