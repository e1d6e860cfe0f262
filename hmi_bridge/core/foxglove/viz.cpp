#include "hmi_bridge/core/foxglove/viz.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "hmi_bridge/core/foxglove/schema_text.h"

namespace usar::bridge::foxglove {

using nlohmann::json;

namespace {

json stamp(SimTime t) {
  const std::int64_t sec = t.ns / 1000000000, nsec = t.ns % 1000000000;
  return {{"sec", sec}, {"nsec", nsec}};
}

json pose(double x, double y, double z, double yaw) {
  return {{"position", {{"x", x}, {"y", y}, {"z", z}}},
          {"orientation", {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(yaw / 2)}, {"w", std::cos(yaw / 2)}}}};
}

json colour(double r, double g, double b, double a) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }

json entity(SimTime t, const std::string& frame, const std::string& id) {
  return {{"timestamp", stamp(t)}, {"frame_id", frame}, {"id", id}, {"lifetime", {{"sec", 0}, {"nsec", 0}}},
          {"frame_locked", false}, {"metadata", json::array()}, {"arrows", json::array()}, {"cubes", json::array()},
          {"spheres", json::array()}, {"cylinders", json::array()}, {"lines", json::array()},
          {"triangles", json::array()}, {"texts", json::array()}, {"models", json::array()}};
}

json line_strip(const std::vector<Vec2>& pts, double z, double thickness, const json& c) {
  json points = json::array();
  for (const auto& p : pts) points.push_back({{"x", p.x()}, {"y", p.y()}, {"z", z}});
  return {{"type", 0},  // LINE_STRIP
          {"pose", pose(0, 0, 0, 0)},
          {"thickness", thickness},
          {"scale_invariant", false},
          {"points", points},
          {"color", c},
          {"colors", json::array()},
          {"indices", json::array()}};
}

const char kB64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64(const std::vector<std::uint8_t>& in) {
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const std::uint32_t v = std::uint32_t{in[i]} << 16 | std::uint32_t{in[i + 1]} << 8 | in[i + 2];
    out += kB64[(v >> 18) & 63];
    out += kB64[(v >> 12) & 63];
    out += kB64[(v >> 6) & 63];
    out += kB64[v & 63];
  }
  if (i + 1 == in.size()) {
    const std::uint32_t v = std::uint32_t{in[i]} << 16;
    out += kB64[(v >> 18) & 63];
    out += kB64[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    const std::uint32_t v = std::uint32_t{in[i]} << 16 | std::uint32_t{in[i + 1]} << 8;
    out += kB64[(v >> 18) & 63];
    out += kB64[(v >> 12) & 63];
    out += kB64[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

}  // namespace

std::string scene_update(SimTime t, const std::string& frame, double size, const std::vector<RobotViz>& robots,
                         const std::vector<VictimViz>& victims) {
  json entities = json::array();
  for (const auto& r : robots) {
    json e = entity(t, frame, "robot/" + r.robot_id);
    const json c = r.offline ? colour(0.5, 0.5, 0.5, 0.9) : r.controlled ? colour(1.0, 0.55, 0.0, 1.0)
                                                                         : colour(0.85, 0.1, 0.1, 1.0);
    e["cubes"].push_back({{"pose", pose(r.pose.x, r.pose.y, 0.15, r.pose.theta)},
                          {"size", {{"x", size}, {"y", size}, {"z", 0.3}}},
                          {"color", c}});
    // Heading marker and a ring when the robot needs attention.
    e["arrows"].push_back({{"pose", pose(r.pose.x, r.pose.y, 0.32, r.pose.theta)},
                           {"shaft_length", size * 0.6},
                           {"shaft_diameter", 0.04},
                           {"head_length", 0.12},
                           {"head_diameter", 0.1},
                           {"color", colour(1, 1, 1, 1)}});
    if (r.needs_attention)
      e["cylinders"].push_back({{"pose", pose(r.pose.x, r.pose.y, 0.01, 0)},
                                {"size", {{"x", size * 2.2}, {"y", size * 2.2}, {"z", 0.02}}},
                                {"bottom_scale", 1.0},
                                {"top_scale", 1.0},
                                {"color", colour(1.0, 0.85, 0.0, 0.6)}});
    e["texts"].push_back({{"pose", pose(r.pose.x, r.pose.y, 0.6, 0)},
                          {"billboard", true},
                          {"font_size", 14.0},
                          {"scale_invariant", true},
                          {"color", colour(1, 1, 1, 1)},
                          {"text", r.robot_id}});
    if (r.path.size() >= 2) e["lines"].push_back(line_strip(r.path, 0.02, 0.03, colour(0.9, 0.3, 0.3, 0.6)));
    if (!r.waypoints.empty()) {
      std::vector<Vec2> route{r.pose.position()};
      route.insert(route.end(), r.waypoints.begin(), r.waypoints.end());
      e["lines"].push_back(line_strip(route, 0.03, 0.04, colour(0.1, 0.8, 0.1, 0.9)));
      for (const auto& w : r.waypoints)
        e["spheres"].push_back({{"pose", pose(w.x(), w.y(), 0.05, 0)},
                                {"size", {{"x", 0.15}, {"y", 0.15}, {"z", 0.15}}},
                                {"color", colour(0.1, 0.8, 0.1, 1)}});
    }
    entities.push_back(std::move(e));
  }
  json ve = entity(t, frame, "victims");
  for (const auto& v : victims) {
    const json c = v.label == VictimLabel::kReal       ? colour(0.1, 0.75, 0.2, 1)
                   : v.label == VictimLabel::kNegative ? colour(0.15, 0.35, 0.95, 1)
                                                       : colour(0.95, 0.8, 0.1, 1);
    ve["cubes"].push_back({{"pose", pose(v.position.x(), v.position.y(), 0.15, 0)},
                           {"size", {{"x", 0.3}, {"y", 0.3}, {"z", 0.3}}},
                           {"color", c}});
    ve["texts"].push_back({{"pose", pose(v.position.x(), v.position.y(), 0.45, 0)},
                           {"billboard", true},
                           {"font_size", 12.0},
                           {"scale_invariant", true},
                           {"color", colour(1, 1, 1, 1)},
                           {"text", "victim " + std::to_string(v.id)}});
  }
  entities.push_back(std::move(ve));
  return json{{"deletions", json::array()}, {"entities", entities}}.dump();
}

std::string laser_scan(SimTime t, const std::string& robot_id, const LaserScan& scan) {
  json ranges = json::array();
  for (float r : scan.ranges) ranges.push_back(std::isfinite(r) ? static_cast<double>(r) : 0.0);
  const double end = scan.ranges.empty() ? scan.angle_min : scan.bearing(scan.ranges.size() - 1);
  return json{{"timestamp", stamp(t)},
              {"frame_id", robot_id + "/base_link"},
              {"pose", pose(0, 0, 0.2, 0)},
              {"start_angle", scan.angle_min},
              {"end_angle", end},
              {"ranges", ranges},
              {"intensities", json::array()}}
      .dump();
}

std::string frame_transforms(SimTime t, const std::string& frame, const std::vector<RobotViz>& robots) {
  json tfs = json::array();
  for (const auto& r : robots)
    tfs.push_back({{"timestamp", stamp(t)},
                   {"parent_frame_id", frame},
                   {"child_frame_id", r.robot_id + "/base_link"},
                   {"translation", {{"x", r.pose.x}, {"y", r.pose.y}, {"z", 0.0}}},
                   {"rotation", {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(r.pose.theta / 2)}, {"w", std::cos(r.pose.theta / 2)}}}});
  return json{{"transforms", tfs}}.dump();
}

std::string grid(SimTime t, const std::string& frame, const GridImage& g) {
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(g.width) * g.height * 4, 0);
  for (std::size_t i = 0; i < g.classes.size() && i * 4 + 3 < rgba.size(); ++i) {
    if (g.classes[i] == 1) {
      rgba[i * 4] = rgba[i * 4 + 1] = rgba[i * 4 + 2] = 150;
      rgba[i * 4 + 3] = 255;
    } else if (g.classes[i] == 2) {
      rgba[i * 4 + 3] = 255;
    }
  }
  json fields = json::array({{{"name", "red"}, {"offset", 0}, {"type", 1}},
                             {{"name", "green"}, {"offset", 1}, {"type", 1}},
                             {{"name", "blue"}, {"offset", 2}, {"type", 1}},
                             {{"name", "alpha"}, {"offset", 3}, {"type", 1}}});
  return json{{"timestamp", stamp(t)},
              {"frame_id", frame},
              {"pose", pose(g.origin_x, g.origin_y, 0.0, 0.0)},
              {"column_count", g.width},
              {"cell_size", {{"x", g.resolution}, {"y", g.resolution}}},
              {"row_stride", g.width * 4},
              {"cell_stride", 4},
              {"fields", fields},
              {"data", base64(rgba)}}
      .dump();
}

const std::string& json_schema(const std::string& type) { return schema_text(type); }

}  // namespace usar::bridge::foxglove
