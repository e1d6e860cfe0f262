#include "robot_controller/config/controller_config_yaml.h"

#include <algorithm>

#include "robot_controller/core/schema_types.h"

namespace usar::controller {

using config::IntRange;
using config::MapReader;
using config::Range;

const std::vector<std::pair<std::string, Mode>>& mode_names() {
  static const std::vector<std::pair<std::string, Mode>> kNames = {
      {"autonomous", Mode::kAutonomous},
      {"teleoperated", Mode::kTeleoperated},
      {"weighted", Mode::kWeighted},
      {"behaviour_switching", Mode::kBehaviourSwitching},
      {"behaviour_weighting", Mode::kBehaviourWeighting},
  };
  return kNames;
}

namespace {

// Reads one schema instance (always a fresh SchemaConfig: behaviours are replaced whole).
void read_schema(MapReader& m, SchemaConfig& s) {
  m.get("type", s.type);
  const SchemaTypeInfo* info = find_schema_type(s.type);
  if (info == nullptr) {
    std::string known;
    for (const auto& t : schema_types()) known += (known.empty() ? "" : ", ") + t.type;
    m.error("type", s.type.empty() ? "every schema needs a type (allowed: " + known + ")"
                                   : "unknown schema type '" + s.type + "' (allowed: " + known + ")");
    return;
  }
  // A schema starts from its type's defaults; the document overrides what it names.
  s.gain = info->gain.default_value;
  s.params = ParamSet::defaults(info->params);
  m.get_param("gain", info->gain, s.gain);
  if (auto p = m.map("params")) {
    for (const auto& spec : info->params) {
      double v = s.params.get_or(spec.name, spec.default_value);
      p->get_param(spec.name, spec, v);
      s.params.set(spec.name, v);
    }
  }
}

void read_behaviours(MapReader& m, std::vector<BehaviourConfig>& behaviours) {
  for (auto& [name, bm] : m.named_maps("behaviours")) {
    BehaviourConfig b;
    b.name = name;
    for (auto& [sname, sm] : bm.named_maps("schemas")) {
      SchemaConfig s;
      s.name = sname;
      read_schema(sm, s);
      b.schemas.push_back(std::move(s));
    }
    auto it = std::find_if(behaviours.begin(), behaviours.end(), [&](const auto& x) { return x.name == name; });
    if (it != behaviours.end())
      *it = std::move(b);
    else
      behaviours.push_back(std::move(b));
  }
}

}  // namespace

void read_behaviour_set(MapReader& m, std::string& active, std::vector<BehaviourConfig>& behaviours) {
  m.get("active", active);
  read_behaviours(m, behaviours);
  if (!behaviours.empty() &&
      std::none_of(behaviours.begin(), behaviours.end(), [&](const auto& b) { return b.name == active; })) {
    std::string known;
    for (const auto& b : behaviours) known += (known.empty() ? "" : ", ") + b.name;
    m.error("active", "active behaviour '" + active + "' is not defined (defined: " + known + ")");
  }
}

void read_controller_config(MapReader& m, ControllerConfig& c) {
  m.get("active_behaviour", c.active_behaviour);
  read_behaviours(m, c.behaviours);
  if (c.behaviours.empty() && c.active_behaviour == "explore") {
    // the built-in thesis behaviour is used
  } else if (std::none_of(c.behaviours.begin(), c.behaviours.end(),
                          [&](const auto& b) { return b.name == c.active_behaviour; })) {
    std::string known = c.behaviours.empty() ? "none" : "";
    for (const auto& b : c.behaviours) known += (known.empty() ? "" : ", ") + b.name;
    m.error("active_behaviour", "behaviour '" + c.active_behaviour + "' is not defined (defined: " + known + ")");
  }
  if (auto md = m.map("mediator")) {
    md->get_enum<Mode>("mode", c.mediator.mode, mode_names());
    md->get("autonomy_weight", c.mediator.autonomy_weight, Range{0.0, 1.0});
    md->get("override", c.mediator.override_on);
    if (auto ev = md->map("evaluator")) {
      ev->get("enabled", c.mediator.evaluator.enabled);
      ev->get("horizon_s", c.mediator.evaluator.horizon_s, Range{0.0, 10.0, "s"});
      ev->get("clearance_m", c.mediator.evaluator.clearance_m, Range{0.0, 5.0, "m"});
      ev->get("obstacle_factor", c.mediator.evaluator.obstacle_factor, Range{0.01, 1.0});
      ev->get("away_factor", c.mediator.evaluator.away_factor, Range{0.01, 1.0});
    }
  }
  if (auto t = m.map("teleop")) {
    t->get("joystick_timeout_s", c.teleop.joystick_timeout_s, Range{0.01, 60.0, "s"});
    t->get("joystick_gain", c.teleop.joystick_gain, Range{0.0, 1000.0});
    t->get("waypoint_gain", c.teleop.waypoint_gain, Range{0.0, 1000.0});
    t->get("waypoint_reached_m", c.teleop.waypoint_reached_m, Range{0.01, 5.0, "m"});
    t->get("max_waypoints", c.teleop.max_waypoints, IntRange{1, 100000});
  }
  if (auto p = m.map("perception")) {
    p->get("identify_range_m", c.perception.identify_range_m, Range{0.0, 100.0, "m"});
    p->get("classify_range_m", c.perception.classify_range_m, Range{0.0, 100.0, "m"});
    p->get("duplicate_threshold_m", c.perception.duplicate_threshold_m, Range{0.0, 10.0, "m"});
    if (c.perception.classify_range_m > c.perception.identify_range_m)
      p->error("classify_range_m", "the robot's classification range (" + format_number(c.perception.classify_range_m) +
                                       " m) cannot exceed the identification range (" +
                                       format_number(c.perception.identify_range_m) + " m)");
  }
  if (auto mp = m.map("map")) {
    mp->get("resolution_m", c.map.resolution_m, Range{0.005, 5.0, "m"});
    mp->get("hit_increment", c.map.hit_increment, IntRange{1, 21});
    mp->get("black_threshold", c.map.black_threshold, IntRange{1, 21});
  }
  if (auto d = m.map("drive")) {
    d->get("max_linear", c.drive.max_linear, Range{0.0, 20.0, "m/s"});
    d->get("max_angular", c.drive.max_angular, Range{0.0, 50.0, "rad/s"});
    d->get("full_speed_magnitude", c.drive.full_speed_magnitude, Range{0.001, 100000.0});
  }
  m.get("sensor_timeout_s", c.sensor_timeout_s, Range{0.01, 60.0, "s"});
  int seed = static_cast<int>(c.seed);
  m.get("seed", seed, IntRange{0, 2147483647});
  c.seed = static_cast<std::uint64_t>(seed);
  m.get("robots_per_process", c.robots_per_process, IntRange{1, 100000});
}

}  // namespace usar::controller
