#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "common/core/geometry.h"
#include "common/core/perception.h"
#include "common/core/rng.h"
#include "common/core/sim_time.h"
#include "common/core/victims.h"
#include "hmi_bridge/core/commands.h"
#include "trials/core/planner.h"

namespace usar::trials {

// The simulated operator of the trials (thesis 5.4): a model of one person at
// the console. It sees only what the console shows (the fleet's merged map,
// robot poses and states, alerts, the registry's victims, and the camera
// blobs of the robot it attends, with colours true only within 3 m) and acts
// only through the operator API, within human limits: one robot at a time, a
// reaction delay, a ceiling on interactions per minute, imprecise clicks.

enum class Policy {
  kTeleoperated,  ///< plans waypoints to unexplored frontiers around known obstacles, robot by robot
  kBlending       ///< leaves robots autonomous; answers stuck / confused alerts; confirms victims
};

struct OperatorProfile {
  Policy policy = Policy::kBlending;
  std::string operator_id = "sim_operator";
  double reaction_delay_s = 2.0;        ///< from seeing something to acting on it
  int max_interactions_per_minute = 20; ///< ceiling on accepted-or-not commands
  double click_sd_m = 0.1;              ///< waypoint imprecision (Gaussian, per axis)
  double dwell_s = 15.0;                ///< teleoperation: time given to one robot before the next
  double waypoint_spacing_m = 1.0;      ///< between the waypoints of a planned route
  int max_route_waypoints = 5;
  double stuck_escape_m = 1.5;          ///< how far an escape waypoint leads a stuck robot
  double gain_step = 0.5;               ///< blending: avoid-static-obstacles gain multiplied by this after repeated stucks
  double min_avoid_gain = 0.5;
  double label_range_m = 3.0;           ///< the operator tells real from negative within this
  double no_progress_s = 12.0;          ///< teleoperation: a robot with waypoints that moved < 0.3 m in this long is replanned
  double grid_cell_m = 0.2;             ///< resolution of the operator's planning grid
  double inflation_m = 0.35;            ///< clearance kept from known obstacles when planning
  double decision_period_s = 0.5;       ///< sim seconds between two looks at the console
  std::uint64_t seed = 1;
};

struct RobotView {
  std::string robot_id;
  Pose2D pose;
  std::vector<Vec2> waypoints;
  bool online = true;
};

struct AlertView {
  std::uint64_t id = 0;
  std::string robot_id;
  std::string kind;      ///< stuck, confused, victim_spotted, controller_offline, safe_stop, operator_neglect
  int severity = 1;      ///< 0 info, 1 warning, 2 critical
  bool acknowledged = false;
};

struct VictimView {
  std::uint32_t id = 0;
  Vec2 position;
  VictimLabel label = VictimLabel::kUnknown;
};

struct OperatorView {
  SimTime now;
  std::vector<RobotView> robots;
  std::vector<AlertView> open_alerts;
  std::vector<VictimView> victims;
  std::vector<Blob> attended_blobs;  ///< the attended robot's camera (what the vision panel shows)
  std::vector<Vec2> obstacles;       ///< centres of the merged map's grey and black cells
  double arena_width = 20.0;
  double arena_height = 20.0;
};

class SimulatedOperator {
 public:
  SimulatedOperator(OperatorProfile profile, std::vector<std::string> robot_ids);

  /// One decision: the commands to send now (possibly none). Deterministic for a profile seed and view sequence.
  std::vector<bridge::OperatorCommand> decide(const OperatorView& view);

  /// The robot whose camera the operator watches.
  const std::string& attended() const { return attended_; }
  std::uint64_t commands_sent() const { return sent_; }

 private:
  bool budget_left(SimTime now) const;
  void spend(SimTime now, std::vector<bridge::OperatorCommand>& out, bridge::OperatorCommand c);
  bridge::CommandHeader header(const std::string& robot);
  const RobotView* robot(const OperatorView& v, const std::string& id) const;
  void update_knowledge(const OperatorView& v);
  void choose_attention(const OperatorView& v, std::vector<bridge::OperatorCommand>& out);
  void act_teleoperated(const OperatorView& v, const RobotView& r, std::vector<bridge::OperatorCommand>& out);
  void act_blending(const OperatorView& v, const RobotView& r, std::vector<bridge::OperatorCommand>& out);
  void label_visible_victims(const OperatorView& v, const RobotView& r, std::vector<bridge::OperatorCommand>& out);
  void send_route(const OperatorView& v, const RobotView& r, const std::vector<Vec2>& path,
                  std::vector<bridge::OperatorCommand>& out);
  Vec2 click(const Vec2& p);

  OperatorProfile p_;
  std::vector<std::string> robots_;
  Rng rng_;
  OperatorGrid grid_;
  std::string attended_;
  SimTime attended_since_;
  std::map<std::uint64_t, SimTime> alert_seen_;  ///< when each alert was first seen
  std::set<std::uint64_t> handled_alerts_;
  std::map<std::string, int> stuck_count_;
  std::map<std::string, double> avoid_gain_;
  std::map<std::string, std::deque<std::pair<SimTime, Vec2>>> progress_;
  std::set<std::uint32_t> labelled_;
  std::deque<SimTime> interactions_;
  std::uint64_t sent_ = 0;
  std::size_t next_robot_ = 0;
};

}  // namespace usar::trials
