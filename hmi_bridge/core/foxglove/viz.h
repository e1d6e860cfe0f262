#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/core/geometry.h"
#include "common/core/perception.h"
#include "common/core/sim_time.h"
#include "hmi_bridge/core/commands.h"

namespace usar::bridge::foxglove {

// Visualisation messages in Foxglove's own schemas, JSON-encoded, so the 3D
// panel of Foxglove or Lichtblick draws the mission without plugins.

struct RobotViz {
  std::string robot_id;
  Pose2D pose;
  bool controlled = false;
  bool needs_attention = false;
  bool offline = false;
  std::vector<Vec2> waypoints;
  std::vector<Vec2> path;
};

struct VictimViz {
  std::uint32_t id = 0;
  Vec2 position;
  VictimLabel label = VictimLabel::kUnknown;
};

/// foxglove.SceneUpdate: robots (cubes; the controlled one orange, others red,
/// grey when offline), victims (green real, blue negative, yellow unidentified),
/// waypoint queues and travelled paths, in frame `frame`.
std::string scene_update(SimTime t, const std::string& frame, double robot_size, const std::vector<RobotViz>& robots,
                         const std::vector<VictimViz>& victims);

/// foxglove.LaserScan of one robot in frame "<robot>/base_link".
std::string laser_scan(SimTime t, const std::string& robot_id, const LaserScan& scan);

/// foxglove.FrameTransforms: `frame` -> "<robot>/base_link" for every robot.
std::string frame_transforms(SimTime t, const std::string& frame, const std::vector<RobotViz>& robots);

/// A cell grid to draw: one byte per cell (row-major from the lower-left
/// corner) holding the thesis's display class: 0 hidden, 1 grey, 2 black.
struct GridImage {
  double resolution = 0.1;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  double origin_x = 0.0;
  double origin_y = 0.0;
  std::vector<std::uint8_t> classes;
};

/// foxglove.Grid with RGBA fields (hidden = transparent, grey, black).
std::string grid(SimTime t, const std::string& frame, const GridImage& g);

/// The JSON Schema text of a Foxglove message type ("foxglove.Grid", ...).
const std::string& json_schema(const std::string& type);

}  // namespace usar::bridge::foxglove
