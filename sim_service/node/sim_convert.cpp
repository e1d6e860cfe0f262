#include "sim_service/node/sim_convert.h"

#include <cmath>

#include "common/dds/convert.h"
#include "common/dds/handle_key.h"

namespace usar::sim {

namespace msg = usar_msgs::msg::dds_;

namespace {

geometry_msgs::msg::dds_::Quaternion_ yaw_quaternion(double yaw) {
  geometry_msgs::msg::dds_::Quaternion_ q;
  q.x_(0.0);
  q.y_(0.0);
  q.z_(std::sin(yaw / 2));
  q.w_(std::cos(yaw / 2));
  return q;
}

std_msgs::msg::dds_::Header_ header(SimTime t, const std::string& frame) {
  std_msgs::msg::dds_::Header_ h;
  h.stamp_(dds::to_msg(t));
  h.frame_id_(frame);
  return h;
}

}  // namespace

void fill_state(const std::string& robot_id, Tick tick, SimTime now, const ActuatorState& a, msg::SimRobotState_& out) {
  out.robot_id(robot_id);
  out.tick(tick);
  out.stamp(dds::to_msg(now));
  out.commanded_linear(a.commanded.linear);
  out.commanded_angular(a.commanded.angular);
  out.applied_linear(a.applied.linear);
  out.applied_angular(a.applied.angular);
  out.safe_stopped(a.safe_stopped);
  out.stop_reason(a.stop_reason);
  out.last_command_tick(a.last_command_tick);
  out.refused_commands(a.refused);
  out.clamped_commands(a.clamped);
  out.last_refusal(a.last_refusal);
  out.last_clamp(a.last_clamp);
  out.deadline_misses(a.deadline_misses);
  out.last_command_stamp(dds::to_msg(a.last_command_time));
}

void fill_truth(const std::string& robot_id, Tick tick, const TruthState& t, msg::GroundTruthRobot_& out) {
  out.robot_id(robot_id);
  out.tick(tick);
  out.pose(dds::to_msg(t.pose));
  out.speed(t.speed);
  out.in_contact(t.in_contact);
  out.wedged(t.wedged);
  out.safe_stopped(t.safe_stopped);
  out.commanded_linear(t.commanded_linear);
}

IncomingCommand to_incoming(const msg::VelocityCommand_& c, int robot, std::optional<std::size_t> partition_robot,
                            const eprosima::fastdds::dds::SampleInfo& info, LoopProbe::TimePoint read_at) {
  IncomingCommand in;
  in.robot = robot;
  in.v = Velocity{c.linear(), c.angular()};
  in.tick = c.tick();
  in.partition_robot = partition_robot;
  in.instance = dds::handle_key(info.instance_handle);  // the 16 octets of the key hash
  in.read_at = read_at;
  return in;
}

void fill_clock(Tick tick, SimTime now, const Profile& p, double achieved_rate, std::uint64_t lockstep_timeouts,
                const std::string& run_id, msg::SimClock_& out) {
  out.tick(tick);
  out.stamp(dds::to_msg(now));
  out.mode(p.sim.clock.mode == ClockMode::kLockstep ? msg::CLOCK_LOCKSTEP : msg::CLOCK_REAL_TIME);
  out.tick_period(p.sim.clock.tick_s);
  out.speed(p.sim.clock.speed);
  out.real_time_factor(achieved_rate);
  out.lockstep_timeouts(lockstep_timeouts);
  out.paused(false);
  out.run_id(run_id);
}

msg::WorldInfo_ to_world_info(const Simulation& sim, const Profile& p, const std::string& run_id) {
  msg::WorldInfo_ w;
  w.name(sim.world().name);
  w.run_id(run_id);
  w.width(sim.world().width);
  w.height(sim.world().height);
  w.tick_period(p.sim.clock.tick_s);
  w.identify_range(p.sim.camera.identify_range_m);
  for (const auto& r : sim.world().robots) {
    msg::RobotInfo_ ri;
    ri.robot_id(r.id);
    ri.start(dds::to_msg(r.pose));
    ri.size(p.sim.robot.size_m);
    ri.max_linear(p.sim.robot.max_linear);
    ri.max_angular(p.sim.robot.max_angular);
    ri.laser_fov(deg_to_rad(p.sim.laser.fov_deg));
    ri.laser_beams(static_cast<uint32_t>(p.sim.laser.beams));
    ri.laser_range(p.sim.laser.range_m);
    ri.camera_fov(deg_to_rad(p.sim.camera.fov_deg));
    ri.camera_range(p.sim.camera.range_m);
    ri.fiducial_range(p.sim.fiducial.range_m);
    w.robots().push_back(ri);
  }
  return w;
}

msg::WorldDescription_ to_world_description(const World& w, const std::string& run_id, const std::string& yaml) {
  msg::WorldDescription_ d;
  d.name(w.name);
  d.run_id(run_id);
  d.seed(w.seed);
  d.width(w.width);
  d.height(w.height);
  d.obstacle_coverage(w.obstacle_coverage());
  for (const Box& b : w.obstacles) {
    msg::Box_ m;
    m.x(b.x);
    m.y(b.y);
    m.width(b.width);
    m.height(b.height);
    m.theta(b.theta);
    d.obstacles().push_back(m);
  }
  for (const Void& v : w.voids) {
    msg::Void_ m;
    m.x(v.x);
    m.y(v.y);
    m.width(v.width);
    m.height(v.height);
    for (const Opening& o : v.openings) {
      msg::Opening_ op;
      op.a(dds::to_point(o.a));
      op.b(dds::to_point(o.b));
      m.openings().push_back(op);
    }
    d.voids().push_back(m);
  }
  for (const Victim& v : w.victims) {
    msg::Victim_ m;
    m.victim_id(v.id);
    m.fiducial_id(v.fiducial_id);
    m.position(dds::to_point(v.position));
    m.real(v.real);
    d.victims().push_back(m);
  }
  for (const RobotStart& r : w.robots) {
    msg::RobotInfo_ ri;
    ri.robot_id(r.id);
    ri.start(dds::to_msg(r.pose));
    d.robots().push_back(ri);
  }
  d.yaml(yaml);
  return d;
}

sensor_msgs::msg::dds_::LaserScan_ to_ros_scan(const std::string& robot_id, const Perception& p) {
  sensor_msgs::msg::dds_::LaserScan_ s;
  s.header_(header(p.stamp, robot_id + "/base_link"));
  s.angle_min_(static_cast<float>(p.laser.angle_min));
  s.angle_max_(static_cast<float>(p.laser.bearing(p.laser.ranges.empty() ? 0 : p.laser.ranges.size() - 1)));
  s.angle_increment_(static_cast<float>(p.laser.angle_increment));
  s.time_increment_(0.0f);
  s.scan_time_(0.1f);
  s.range_min_(static_cast<float>(p.laser.range_min));
  s.range_max_(static_cast<float>(p.laser.range_max));
  s.ranges_(p.laser.ranges);
  return s;
}

nav_msgs::msg::dds_::Odometry_ to_ros_odom(const std::string& robot_id, const std::string& map_frame, const Perception& p) {
  nav_msgs::msg::dds_::Odometry_ o;
  o.header_(header(p.stamp, map_frame));
  o.child_frame_id_(robot_id + "/base_link");
  o.pose_().pose_().position_().x_(p.pose.x);
  o.pose_().pose_().position_().y_(p.pose.y);
  o.pose_().pose_().orientation_(yaw_quaternion(p.pose.theta));
  o.twist_().twist_().linear_().x_(p.linear);
  o.twist_().twist_().angular_().z_(p.angular);
  return o;
}

tf2_msgs::msg::dds_::TFMessage_ to_ros_tf(const std::vector<std::string>& robot_ids, const std::vector<Pose2D>& poses,
                                          const std::string& map_frame, SimTime now) {
  tf2_msgs::msg::dds_::TFMessage_ tf;
  for (std::size_t i = 0; i < robot_ids.size() && i < poses.size(); ++i) {
    geometry_msgs::msg::dds_::TransformStamped_ t;
    t.header_(header(now, map_frame));
    t.child_frame_id_(robot_ids[i] + "/base_link");
    t.transform_().translation_().x_(poses[i].x);
    t.transform_().translation_().y_(poses[i].y);
    t.transform_().rotation_(yaw_quaternion(poses[i].theta));
    tf.transforms_().push_back(t);
  }
  return tf;
}

}  // namespace usar::sim
