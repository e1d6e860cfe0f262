#pragma once

#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "common/core/geometry.h"
#include "common/core/robot_status.h"
#include "common/core/sim_time.h"
#include "hmi_bridge/core/bridge_config.h"
#include "hmi_bridge/core/foxglove/viz.h"
#include "hmi_bridge/core/searched_layer.h"

namespace usar::bridge {

enum class Attention { kOk, kNeedsAttention, kOperatorInControl, kOffline };
const char* attention_name(Attention a);

/// A robot is online while its newest status is younger than this (fleet state, visualisation).
inline constexpr std::chrono::seconds kStatusTimeout{2};

/// What the bridge knows about one robot, from its status, attention and alerts.
struct RobotSummary {
  RobotStatus status;  ///< the newest (status.robot_id is the robot's id also before one arrived)
  Attention attention = Attention::kOk;
  std::string attention_message;
  int open_alerts = 0;
  bool has_status = false;
  std::chrono::steady_clock::time_point last_status{};
};

/// Fleet aggregation: the latest summary of every robot, plus each robot's
/// recent path (RecentPaths: hmi.paths) for the console and visualisation.
class FleetView {
 public:
  explicit FleetView(PathsConfig paths = {}) : paths_(paths) {}
  /// Applies a status; keeps attention and alert counts.
  void update_status(const RobotStatus& s, std::chrono::steady_clock::time_point now);
  void update_attention(const std::string& robot_id, Attention a, const std::string& message, int open_alerts);
  const std::map<std::string, RobotSummary>& robots() const { return robots_; }
  /// The robot's recent path, oldest first.
  std::vector<Vec2> path(const std::string& robot_id) const { return paths_.positions(robot_id); }
  const RecentPaths& paths() const { return paths_; }
  /// The pose of every robot with a status, by robot id.
  std::vector<Pose2D> poses() const;
  /// A robot is online while its status is younger than `timeout`.
  bool online(const std::string& robot_id, std::chrono::steady_clock::time_point now,
              std::chrono::steady_clock::duration timeout) const;
  /// The robots with a status, for the Foxglove scene and transforms at `now`: `controlled` is
  /// the operator's robot; offline if its status is older than kStatusTimeout or its attention says so.
  std::vector<foxglove::RobotViz> viz(std::chrono::steady_clock::time_point now, const std::string& controlled) const;
  /// One line per robot: "robot_1   t=  12.3s (  3.20,  4.10) 0.42 m/s weighted/explore ok".
  std::vector<std::string> status_lines() const;

 private:
  std::map<std::string, RobotSummary> robots_;
  RecentPaths paths_;
};

}  // namespace usar::bridge
