#include "intervention/node/intervention_convert.h"

#include <cstdio>

#include "common/dds/convert.h"

namespace usar::intervention {

FrameInput from_msg(const msg::SensorFrame_& m) {
  FrameInput f;
  f.robot_id = m.robot_id();
  f.tick = m.tick();
  f.stamp = dds::from_msg(m.stamp());
  f.pose = dds::from_msg(m.odom().pose());
  f.linear = m.odom().linear();
  f.angular = m.odom().angular();
  f.fiducials.reserve(m.fiducials().size());
  for (const auto& fid : m.fiducials()) f.fiducials.push_back(fid.id());
  return f;
}

CommandInput from_msg(const msg::VelocityCommand_& m) {
  return CommandInput{m.robot_id(), m.tick(), Velocity{m.linear(), m.angular()}};
}

SimStateInput from_msg(const msg::SimRobotState_& m) {
  SimStateInput s;
  s.robot_id = m.robot_id();
  s.tick = m.tick();
  s.safe_stopped = m.safe_stopped();
  s.stop_reason = m.stop_reason();
  s.last_command_tick = m.last_command_tick();
  return s;
}

CandidatesInput from_msg(const msg::VictimCandidates_& m) {
  CandidatesInput c;
  c.robot_id = m.robot_id();
  c.tick = m.tick();
  c.objects.reserve(m.candidates().size());
  for (const auto& v : m.candidates()) {
    ObjectOfInterest o;
    o.position = dds::from_msg(v.position());
    o.range = v.range();
    o.bearing = v.bearing();
    o.classified = dds::from_msg(v.classified());
    o.sightings = v.sightings();
    c.objects.push_back(o);
  }
  return c;
}

ClockInput from_msg(const msg::SimClock_& m) {
  return ClockInput{m.tick(), dds::from_msg(m.stamp()), m.tick_period(), m.mode() == msg::CLOCK_LOCKSTEP};
}

FleetInput from_msg(const msg::FleetState_& m) { return FleetInput{m.controlled_robot()}; }

AlertCommandInput from_msg(const msg::AlertCommand_& m) {
  AlertCommandInput c;
  c.command_id = m.command_id();
  c.operator_id = m.operator_id();
  c.alert_id = m.alert_id();
  c.note = m.note();
  switch (m.action()) {
    case msg::ALERT_ACKNOWLEDGE: c.action = AlertAction::kAcknowledge; break;
    case msg::ALERT_RESOLVE: c.action = AlertAction::kResolve; break;
    default: c.action = AlertAction::kUnknown; break;
  }
  return c;
}

msg::AlertSeverity_ to_msg(Severity s) {
  switch (s) {
    case Severity::kInfo: return msg::SEVERITY_INFO;
    case Severity::kWarning: return msg::SEVERITY_WARNING;
    case Severity::kCritical: return msg::SEVERITY_CRITICAL;
  }
  return msg::SEVERITY_WARNING;
}

namespace {

msg::AlertState_ to_msg(AlertState s) {
  switch (s) {
    case AlertState::kRaised: return msg::ALERT_RAISED;
    case AlertState::kAcknowledged: return msg::ALERT_ACKNOWLEDGED;
    case AlertState::kResolved: return msg::ALERT_RESOLVED;
  }
  return msg::ALERT_RAISED;
}

msg::AttentionLevel_ to_msg(AttentionLevel l) {
  switch (l) {
    case AttentionLevel::kOk: return msg::ATTENTION_OK;
    case AttentionLevel::kNeedsAttention: return msg::ATTENTION_NEEDS_ATTENTION;
    case AttentionLevel::kOperatorInControl: return msg::ATTENTION_OPERATOR_IN_CONTROL;
    case AttentionLevel::kOffline: return msg::ATTENTION_OFFLINE;
  }
  return msg::ATTENTION_OK;
}

}  // namespace

msg::Alert_ to_msg(const Alert& a) {
  msg::Alert_ m;
  m.alert_id(a.id);
  m.robot_id(a.robot_id);
  m.recogniser(a.recogniser);
  m.kind(a.kind);
  m.severity(to_msg(a.severity));
  m.state(to_msg(a.state));
  m.message(a.message);
  m.evidence().reserve(a.evidence.size());
  for (const auto& e : a.evidence) {
    msg::Evidence_ ev;
    ev.name(e.name);
    ev.value(e.value);
    m.evidence().push_back(ev);
  }
  m.raised_tick(a.raised_tick);
  m.raised_at(dds::to_msg(a.raised_at));
  m.acknowledged_at(dds::to_msg(a.acknowledged_at));
  m.acknowledged_by(a.acknowledged_by);
  m.resolved_at(dds::to_msg(a.resolved_at));
  m.resolved_by(a.resolved_by);
  m.escalations(a.escalations);
  return m;
}

msg::AttentionState_ to_msg(const AttentionState& s) {
  msg::AttentionState_ m;
  m.robot_id(s.robot_id);
  m.level(to_msg(s.level));
  m.message(s.message);
  m.top_alert_id(s.top_alert_id);
  m.top_severity(to_msg(s.top_severity));
  m.open_alerts(s.open_alerts);
  m.stamp(dds::to_msg(s.stamp));
  return m;
}

msg::CommandReply_ to_msg(const CommandReplyOutput& r) {
  msg::CommandReply_ m;
  m.command_id(r.command_id);
  m.operator_id(r.operator_id);
  m.command_kind("alert");
  m.robot_id(r.robot_id);
  m.status(r.accepted ? msg::REPLY_ACCEPTED : msg::REPLY_REJECTED);
  m.reason(r.reason);
  m.stamp(dds::to_msg(r.stamp));
  return m;
}

std::string writer_id(const eprosima::fastrtps::rtps::InstanceHandle_t& h) {
  std::string out;
  out.reserve(32);
  char buf[4];
  for (std::size_t i = 0; i < 16; ++i) {
    std::snprintf(buf, sizeof buf, "%02x", static_cast<unsigned>(h.value[i]));
    out += buf;
  }
  return out;
}

}  // namespace usar::intervention
