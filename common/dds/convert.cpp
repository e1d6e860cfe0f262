#include "common/dds/convert.h"

#include <algorithm>
#include <limits>

namespace usar::dds {

builtin_interfaces::msg::dds_::Time_ to_msg(SimTime t) {
  builtin_interfaces::msg::dds_::Time_ m;
  std::int64_t sec = t.ns / 1000000000;
  std::int64_t nsec = t.ns % 1000000000;
  if (nsec < 0) {
    nsec += 1000000000;
    --sec;
  }
  m.sec_(static_cast<int32_t>(sec));
  m.nanosec_(static_cast<uint32_t>(nsec));
  return m;
}

SimTime from_msg(const builtin_interfaces::msg::dds_::Time_& t) {
  return SimTime{static_cast<std::int64_t>(t.sec_()) * 1000000000 + static_cast<std::int64_t>(t.nanosec_())};
}

usar_msgs::msg::dds_::Pose2D_ to_msg(const Pose2D& p) {
  usar_msgs::msg::dds_::Pose2D_ m;
  m.x(p.x);
  m.y(p.y);
  m.theta(p.theta);
  return m;
}

Pose2D from_msg(const usar_msgs::msg::dds_::Pose2D_& p) { return Pose2D{p.x(), p.y(), p.theta()}; }

usar_msgs::msg::dds_::Point2D_ to_point(const Vec2& v) {
  usar_msgs::msg::dds_::Point2D_ m;
  m.x(v.x());
  m.y(v.y());
  return m;
}

Vec2 from_msg(const usar_msgs::msg::dds_::Point2D_& p) { return {p.x(), p.y()}; }

ControlMode from_msg(usar_msgs::msg::dds_::Mode_ m) {
  namespace msg = usar_msgs::msg::dds_;
  switch (m) {
    case msg::MODE_AUTONOMOUS: return ControlMode::kAutonomous;
    case msg::MODE_TELEOPERATED: return ControlMode::kTeleoperated;
    case msg::MODE_WEIGHTED: return ControlMode::kWeighted;
    case msg::MODE_BEHAVIOUR_SWITCHING: return ControlMode::kBehaviourSwitching;
    case msg::MODE_BEHAVIOUR_WEIGHTING: return ControlMode::kBehaviourWeighting;
  }
  return ControlMode::kUnknown;
}

usar_msgs::msg::dds_::Mode_ to_msg(ControlMode m) {
  namespace msg = usar_msgs::msg::dds_;
  switch (m) {
    case ControlMode::kAutonomous: return msg::MODE_AUTONOMOUS;
    case ControlMode::kTeleoperated: return msg::MODE_TELEOPERATED;
    case ControlMode::kWeighted: return msg::MODE_WEIGHTED;
    case ControlMode::kBehaviourSwitching: return msg::MODE_BEHAVIOUR_SWITCHING;
    case ControlMode::kBehaviourWeighting: return msg::MODE_BEHAVIOUR_WEIGHTING;
    case ControlMode::kUnknown: break;
  }
  return kUnknownMode;
}

RobotStatus from_msg(const usar_msgs::msg::dds_::RobotStatus_& m) {
  RobotStatus s;
  s.robot_id = m.robot_id();
  s.tick = m.tick();
  s.stamp = from_msg(m.stamp());
  s.pose = from_msg(m.pose());
  s.mode = from_msg(m.mode());
  s.behaviour = m.behaviour();
  s.fsm_state = m.fsm_state();
  s.linear = m.linear();
  s.angular = m.angular();
  s.stop_reason = m.stop_reason();
  s.waypoints.reserve(m.waypoints().size());
  for (const auto& w : m.waypoints()) s.waypoints.push_back(from_msg(w));
  s.map_seq = m.map_seq();
  s.operator_input_age = m.operator_input_age();
  return s;
}

usar_msgs::msg::dds_::GridInfo_ to_msg(const GridGeometry& g) {
  usar_msgs::msg::dds_::GridInfo_ m;
  m.resolution(static_cast<float>(g.resolution));
  m.width(static_cast<std::uint32_t>(g.width));
  m.height(static_cast<std::uint32_t>(g.height));
  m.origin_x(g.origin_x);
  m.origin_y(g.origin_y);
  return m;
}

GridGeometry from_msg(const usar_msgs::msg::dds_::GridInfo_& m) {
  constexpr auto kMax = static_cast<std::uint32_t>(std::numeric_limits<int>::max());
  GridGeometry g;
  g.resolution = m.resolution();
  g.width = m.width() > kMax ? 0 : static_cast<int>(m.width());
  g.height = m.height() > kMax ? 0 : static_cast<int>(m.height());
  g.origin_x = m.origin_x();
  g.origin_y = m.origin_y();
  return g;
}

VictimLabel from_msg(usar_msgs::msg::dds_::VictimLabel_ l) {
  namespace msg = usar_msgs::msg::dds_;
  switch (l) {
    case msg::LABEL_REAL: return VictimLabel::kReal;
    case msg::LABEL_NEGATIVE: return VictimLabel::kNegative;
    default: return VictimLabel::kUnknown;
  }
}

usar_msgs::msg::dds_::VictimLabel_ to_msg(VictimLabel l) {
  namespace msg = usar_msgs::msg::dds_;
  switch (l) {
    case VictimLabel::kReal: return msg::LABEL_REAL;
    case VictimLabel::kNegative: return msg::LABEL_NEGATIVE;
    case VictimLabel::kUnknown: break;
  }
  return msg::LABEL_UNKNOWN;
}

RegistryRecord from_msg(const usar_msgs::msg::dds_::VictimRecord_& m) {
  return RegistryRecord{m.victim_id(), from_msg(m.position()), from_msg(m.label())};
}

SimTime decided_at(const usar_msgs::msg::dds_::VictimRecord_& r) {
  return std::max(from_msg(r.first_seen()), from_msg(r.labelled_at()));
}

}  // namespace usar::dds
