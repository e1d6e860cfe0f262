#include "hmi_bridge/convert/bridge_convert.h"

#include <usar_idl/operatorPubSubTypes.h>

#include <cstring>
#include <exception>

#include "common/dds/command_convert.h"
#include "common/dds/convert.h"

namespace usar::bridge {

namespace {

template <class E>
std::string bad_enum(const char* field, E v, const char* allowed) {
  return std::string(field) + " = " + std::to_string(static_cast<long long>(v)) + " is not a valid value (allowed: " +
         allowed + ")";
}

}  // namespace

CommandHeader header_of(const msg::SelectRobot_& m) { return {m.command_id(), m.operator_id(), m.robot_id()}; }
CommandHeader header_of(const msg::VictimLabelCommand_& m) { return {m.command_id(), m.operator_id(), ""}; }
CommandHeader header_of(const msg::AlertCommand_& m) { return {m.command_id(), m.operator_id(), ""}; }

Converted from_msg(const msg::SelectRobot_& m) { return OperatorCommand{SelectCommand{header_of(m)}}; }

// The robot commands' bodies convert with the controller's own conversion (common/dds/command_convert.h);
// the refusals of malformed enums are the bridge's.

Converted from_msg(const msg::JoystickCommand_& m) {
  const JoystickInput in = dds::from_msg(m);
  return OperatorCommand{JoystickCommand{header_of(m), in.forward, in.left, in.released}};
}

Converted from_msg(const msg::WaypointCommand_& m) {
  std::optional<WaypointInput> in = dds::from_msg(m);
  if (!in) return bad_enum("action", m.action(), "WAYPOINT_ADD, WAYPOINT_CLEAR, WAYPOINT_SET_GAIN");
  return OperatorCommand{WaypointCommand{header_of(m), in->action, std::move(in->points), in->gain}};
}

Converted from_msg(const msg::BehaviourCommand_& m) {
  std::optional<BehaviourRequest> in = dds::from_msg(m);
  if (!in)
    return bad_enum("action", m.action(),
                    "BEHAVIOUR_SWITCH, BEHAVIOUR_ADD, BEHAVIOUR_REMOVE, BEHAVIOUR_ADD_SCHEMA, BEHAVIOUR_REMOVE_SCHEMA, "
                    "BEHAVIOUR_SET_PARAM, BEHAVIOUR_SAVE, BEHAVIOUR_LOAD");
  return OperatorCommand{BehaviourCommand{header_of(m), in->action, std::move(in->behaviour), std::move(in->schema),
                                          std::move(in->schema_type), std::move(in->param), in->value,
                                          std::move(in->document)}};
}

Converted from_msg(const msg::ModeCommand_& m) {
  const std::optional<ModeInput> in = dds::from_msg(m);
  if (!in) return bad_enum("action", m.action(), "MODE_ACTION_SET_MODE, MODE_ACTION_SET_WEIGHT, MODE_ACTION_SET_OVERRIDE");
  ModeCommand c;
  c.h = header_of(m);
  c.action = in->action;
  if (in->mode >= 0 && in->mode <= static_cast<int>(controller::Mode::kBehaviourWeighting))
    c.mode = static_cast<controller::Mode>(in->mode);
  else if (c.action == ModeAction::kSetMode)
    return bad_enum("mode", m.mode(),
                    "MODE_AUTONOMOUS, MODE_TELEOPERATED, MODE_WEIGHTED, MODE_BEHAVIOUR_SWITCHING, "
                    "MODE_BEHAVIOUR_WEIGHTING");
  c.autonomy_weight = in->autonomy_weight;
  c.override_on = in->override_on;
  return OperatorCommand{std::move(c)};
}

Converted from_msg(const msg::EmergencyStop_& m) {
  EstopCommand c;
  c.h = header_of(m);
  switch (m.action()) {
    case msg::STOP_ENGAGE: c.engage = true; break;
    case msg::STOP_RELEASE: c.engage = false; break;
    default: return bad_enum("action", m.action(), "STOP_ENGAGE, STOP_RELEASE");
  }
  return OperatorCommand{std::move(c)};
}

Converted from_msg(const msg::VictimLabelCommand_& m) {
  LabelCommand c;
  c.h = header_of(m);
  c.victim_id = m.victim_id();
  switch (m.label()) {
    case msg::LABEL_UNKNOWN: c.label = VictimLabel::kUnknown; break;
    case msg::LABEL_REAL: c.label = VictimLabel::kReal; break;
    case msg::LABEL_NEGATIVE: c.label = VictimLabel::kNegative; break;
    default: return bad_enum("label", m.label(), "LABEL_REAL, LABEL_NEGATIVE");
  }
  return OperatorCommand{std::move(c)};
}

Converted from_msg(const msg::AlertCommand_& m) {
  AlertCommand c;
  c.h = header_of(m);
  c.alert_id = m.alert_id();
  switch (m.action()) {
    case msg::ALERT_ACKNOWLEDGE: c.acknowledge = true; break;
    case msg::ALERT_RESOLVE: c.acknowledge = false; break;
    default: return bad_enum("action", m.action(), "ALERT_ACKNOWLEDGE, ALERT_RESOLVE");
  }
  c.note = m.note();
  return OperatorCommand{std::move(c)};
}

namespace {
template <class M>
void fill_header(M& m, const CommandHeader& h) {
  m.command_id(h.command_id);
  m.operator_id(h.operator_id);
  m.robot_id(h.robot_id);
}
}  // namespace

msg::SelectRobot_ to_msg(const SelectCommand& c) {
  msg::SelectRobot_ m;
  fill_header(m, c.h);
  return m;
}

msg::VictimLabelCommand_ to_msg(const LabelCommand& c) {
  msg::VictimLabelCommand_ m;  // victims are fleet-wide: no robot in the header
  m.command_id(c.h.command_id);
  m.operator_id(c.h.operator_id);
  m.victim_id(c.victim_id);
  m.label(dds::to_msg(c.label));
  return m;
}

msg::JoystickCommand_ to_msg(const JoystickCommand& c) {
  msg::JoystickCommand_ m = dds::to_msg(JoystickInput{c.forward, c.left, c.released});
  fill_header(m, c.h);
  return m;
}

msg::WaypointCommand_ to_msg(const WaypointCommand& c) {
  msg::WaypointCommand_ m = dds::to_msg(WaypointInput{c.action, c.points, c.gain});
  fill_header(m, c.h);
  return m;
}

msg::BehaviourCommand_ to_msg(const BehaviourCommand& c) {
  msg::BehaviourCommand_ m =
      dds::to_msg(BehaviourRequest{c.action, c.behaviour, c.schema, c.schema_type, c.param, c.value, c.document});
  fill_header(m, c.h);
  return m;
}

msg::ModeCommand_ to_msg(const ModeCommand& c) {
  msg::ModeCommand_ m =
      dds::to_msg(ModeInput{c.action, static_cast<int>(c.mode), c.autonomy_weight, c.override_on});
  fill_header(m, c.h);
  return m;
}

msg::EmergencyStop_ to_msg(const EstopCommand& c) {
  msg::EmergencyStop_ m;
  fill_header(m, c.h);
  m.action(c.engage ? msg::STOP_ENGAGE : msg::STOP_RELEASE);
  return m;
}

msg::AlertCommand_ to_msg(const AlertCommand& c) {
  msg::AlertCommand_ m;
  m.command_id(c.h.command_id);
  m.operator_id(c.h.operator_id);
  m.alert_id(c.alert_id);
  m.action(c.acknowledge ? msg::ALERT_ACKNOWLEDGE : msg::ALERT_RESOLVE);
  m.note(c.note);
  return m;
}

msg::CommandReply_ to_msg(const Reply& r, SimTime now) {
  msg::CommandReply_ m;
  m.command_id(r.command_id);
  m.operator_id(r.operator_id);
  m.command_kind(r.command_kind);
  m.robot_id(r.robot_id);
  m.status(r.accepted ? msg::REPLY_ACCEPTED : msg::REPLY_REJECTED);
  m.reason(r.reason);
  m.detail(r.detail);
  m.stamp(dds::to_msg(now));
  return m;
}

Reply from_msg(const msg::CommandReply_& m) {
  Reply r;
  r.command_id = m.command_id();
  r.operator_id = m.operator_id();
  r.command_kind = m.command_kind();
  r.robot_id = m.robot_id();
  r.accepted = m.status() == msg::REPLY_ACCEPTED;
  r.reason = m.reason();
  r.detail = m.detail();
  return r;
}

Attention attention_from(msg::AttentionLevel_ a) {
  switch (a) {
    case msg::ATTENTION_NEEDS_ATTENTION: return Attention::kNeedsAttention;
    case msg::ATTENTION_OPERATOR_IN_CONTROL: return Attention::kOperatorInControl;
    case msg::ATTENTION_OFFLINE: return Attention::kOffline;
    default: return Attention::kOk;
  }
}

msg::AttentionLevel_ attention_to(Attention a) {
  switch (a) {
    case Attention::kNeedsAttention: return msg::ATTENTION_NEEDS_ATTENTION;
    case Attention::kOperatorInControl: return msg::ATTENTION_OPERATOR_IN_CONTROL;
    case Attention::kOffline: return msg::ATTENTION_OFFLINE;
    case Attention::kOk: return msg::ATTENTION_OK;
  }
  return msg::ATTENTION_OK;
}

msg::FleetRobot_ to_msg(const RobotSummary& r, bool online) {
  msg::FleetRobot_ fr;
  fr.robot_id(r.status.robot_id);
  fr.pose(dds::to_msg(r.status.pose));
  // Before a robot's first status (an alert came first) its line has always said MODE_AUTONOMOUS.
  fr.mode(r.has_status ? dds::to_msg(r.status.mode) : msg::MODE_AUTONOMOUS);
  fr.behaviour(r.status.behaviour);
  fr.fsm_state(r.status.fsm_state);
  fr.attention(attention_to(r.attention));
  fr.attention_message(r.attention_message);
  fr.open_alerts(static_cast<std::uint32_t>(r.open_alerts));
  fr.online(online);
  fr.last_tick(r.status.tick);
  return fr;
}

RobotKnowledge from_msg(const msg::BehaviourSet_& m) {
  RobotKnowledge k;
  k.robot_id = m.robot_id();
  k.active_behaviour = m.active();
  for (const auto& b : m.behaviours()) {
    BehaviourInfo bi;
    bi.name = b.name();
    for (const auto& s : b.schemas()) bi.schemas.push_back({s.name(), s.type()});
    k.behaviours.push_back(std::move(bi));
  }
  for (const auto& t : m.schema_types()) {
    SchemaTypeRanges r;
    r.type = t.type();
    for (const auto& p : t.params())
      r.params.push_back(ParamSpec{p.name(), p.default_value(), p.min(), p.max(), p.unit(), p.description(), false});
    k.schema_types.push_back(std::move(r));
  }
  return k;
}

msg::VictimRecord_ to_msg(const VictimRecord& r) {
  msg::VictimRecord_ m;
  m.victim_id(r.id);
  m.position(dds::to_point(r.position));
  m.label(dds::to_msg(r.label));
  m.label_source(r.label_source);
  m.labelled_by(r.labelled_by);
  m.first_seen_by(r.first_seen_by);
  m.first_seen(dds::to_msg(r.first_seen));
  m.labelled_at(dds::to_msg(r.labelled_at));
  m.sightings(r.sightings);
  m.revision(r.revision);
  return m;
}

std::vector<Candidate> from_msg(const msg::VictimCandidates_& m) {
  std::vector<Candidate> out;
  for (const auto& c : m.candidates()) out.push_back({dds::from_msg(c.position()), dds::from_msg(c.classified())});
  return out;
}

msg::InteractionCounts_ to_msg(const InteractionCounter::Snapshot& s, SimTime now) {
  msg::InteractionCounts_ m;
  m.operator_id(s.operator_id);
  m.stamp(dds::to_msg(now));
  m.total(s.total);
  m.rejected(s.rejected);
  for (const auto& e : s.entries) {
    msg::InteractionCount_ c;
    c.robot_id(e.robot_id);
    c.kind(e.kind);
    c.count(e.count);
    m.counts().push_back(c);
  }
  return m;
}

JsonCommand parse_operator_cdr(CommandKind kind, std::string_view payload) {
  auto decode = [&](auto type, auto msg_v) -> JsonCommand {
    using Msg = decltype(msg_v);
    eprosima::fastrtps::rtps::SerializedPayload_t p(static_cast<std::uint32_t>(payload.size()));
    // An empty payload has no buffer (p.data is null): memcpy from or to null is undefined.
    if (!payload.empty()) std::memcpy(p.data, payload.data(), payload.size());
    p.length = static_cast<std::uint32_t>(payload.size());
    Msg m;
    bool ok = false;
    try {
      ok = type.deserialize(&p, &m);
    } catch (const std::exception&) {
      ok = false;
    }
    if (!ok) return JsonCommandError{std::string("the CDR payload does not decode as ") + type.getName()};
    Converted c = from_msg(m);
    if (auto* why = std::get_if<std::string>(&c)) return JsonCommandError{"malformed command: " + *why};
    return std::get<OperatorCommand>(c);
  };
  switch (kind) {
    case CommandKind::kSelect: return decode(msg::SelectRobot_PubSubType{}, msg::SelectRobot_{});
    case CommandKind::kJoystick: return decode(msg::JoystickCommand_PubSubType{}, msg::JoystickCommand_{});
    case CommandKind::kWaypoints: return decode(msg::WaypointCommand_PubSubType{}, msg::WaypointCommand_{});
    case CommandKind::kBehaviour: return decode(msg::BehaviourCommand_PubSubType{}, msg::BehaviourCommand_{});
    case CommandKind::kMode: return decode(msg::ModeCommand_PubSubType{}, msg::ModeCommand_{});
    case CommandKind::kEstop: return decode(msg::EmergencyStop_PubSubType{}, msg::EmergencyStop_{});
    case CommandKind::kLabel: return decode(msg::VictimLabelCommand_PubSubType{}, msg::VictimLabelCommand_{});
    case CommandKind::kAlert: return decode(msg::AlertCommand_PubSubType{}, msg::AlertCommand_{});
  }
  return JsonCommandError{"unknown command kind"};
}

ParticipantKey participant_of(const eprosima::fastrtps::rtps::InstanceHandle_t& h) {
  ParticipantKey k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = h.value[i];  // GUID prefix, then entity id (InstanceHandle_t = GUID)
  return k;
}

}  // namespace usar::bridge
