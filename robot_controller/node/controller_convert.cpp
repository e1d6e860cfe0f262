#include "robot_controller/node/controller_convert.h"

#include "common/dds/convert.h"
#include "common/dds/perception_convert.h"

namespace usar::controller {

namespace msg = usar_msgs::msg::dds_;

void from_sensor_frame(const msg::SensorFrame_& m, Perception& out) { dds::from_frame(m, out); }

void fill_command(const std::string& robot_id, Tick tick, SimTime stamp, const Velocity& v, msg::VelocityCommand_& out) {
  out.robot_id(robot_id);
  out.tick(tick);
  out.stamp(dds::to_msg(stamp));
  out.linear(v.linear);
  out.angular(v.angular);
}

msg::Mode_ to_msg(Mode m) {
  switch (m) {
    case Mode::kAutonomous: return msg::MODE_AUTONOMOUS;
    case Mode::kTeleoperated: return msg::MODE_TELEOPERATED;
    case Mode::kWeighted: return msg::MODE_WEIGHTED;
    case Mode::kBehaviourSwitching: return msg::MODE_BEHAVIOUR_SWITCHING;
    case Mode::kBehaviourWeighting: return msg::MODE_BEHAVIOUR_WEIGHTING;
  }
  return msg::MODE_AUTONOMOUS;
}

msg::ActionVector_ to_msg(const ActionVector& v) {
  msg::ActionVector_ m;
  m.magnitude(v.magnitude());
  m.orientation(v.orientation());
  return m;
}

void fill_status(const std::string& robot_id, Tick tick, SimTime stamp, const Pose2D& pose, const ControllerConfig& cfg,
                 const std::string& behaviour, const TickOutput& out, double sensor_age, std::uint32_t compute_us,
                 msg::RobotStatus_& s) {
  s.robot_id(robot_id);
  s.tick(tick);
  s.stamp(dds::to_msg(stamp));
  s.pose(dds::to_msg(pose));
  s.mode(to_msg(cfg.mediator.mode));
  s.autonomy_weight(cfg.mediator.autonomy_weight);
  s.override_active(cfg.mediator.override_on);
  s.emergency_stop(false);
  s.behaviour(behaviour);
  s.fsm_state("explore");
  s.schemas().resize(out.schemas.size());
  for (std::size_t i = 0; i < out.schemas.size(); ++i) {
    auto& so = s.schemas()[i];
    so.name(out.schemas[i].name);
    so.type(out.schemas[i].type);
    so.gain(out.schemas[i].gain);
    so.vector(to_msg(out.schemas[i].vector));
  }
  s.autonomy(to_msg(out.autonomy));
  s.blended(to_msg(out.blended));
  s.linear(out.command.linear);
  s.angular(out.command.angular);
  s.stop_reason(out.stop_reason);
  s.sensor_age(sensor_age);
  s.operator_input_age(-1.0);
  s.tick_compute_us(compute_us);
}

}  // namespace usar::controller
