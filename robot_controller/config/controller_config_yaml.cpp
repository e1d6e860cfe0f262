#include "robot_controller/config/controller_config_yaml.h"

#include <algorithm>

#include "common/lockstep/protocol.h"
#include "robot_controller/core/behaviour.h"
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
    m.error("type", s.type.empty() ? "every schema needs a type (allowed: " + schema_type_names() + ")"
                                   : "unknown schema type '" + s.type + "' (allowed: " + schema_type_names() + ")");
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

}  // namespace

void read_behaviours(MapReader& m, std::vector<BehaviourConfig>& behaviours) {
  for (auto& [name, bm] : m.named_maps("behaviours")) {
    BehaviourConfig b;
    b.name = name;
    if (!valid_name(name)) bm.error("", "behaviour name '" + name + "' is not 1-64 of [A-Za-z0-9_-]");
    for (auto& [sname, sm] : bm.named_maps("schemas")) {
      SchemaConfig s;
      s.name = sname;
      if (!valid_name(sname)) sm.error("", "schema name '" + sname + "' is not 1-64 of [A-Za-z0-9_-]");
      read_schema(sm, s);
      b.schemas.push_back(std::move(s));
    }
    if (static_cast<int>(b.schemas.size()) > kMaxSchemasPerBehaviour)
      bm.error("schemas", "at most " + std::to_string(kMaxSchemasPerBehaviour) + " schemas per behaviour");
    auto it = std::find_if(behaviours.begin(), behaviours.end(), [&n = name](const auto& x) { return x.name == n; });
    if (it != behaviours.end())
      *it = std::move(b);
    else
      behaviours.push_back(std::move(b));
  }
}

void read_controller_config(MapReader& m, ControllerConfig& c) {
  m.get("active_behaviour", c.active_behaviour);
  m.get("state_dir", c.state_dir);
  m.get("restore_state", c.restore_state);
  read_behaviours(m, c.behaviours);
  if (auto md = m.map("mediator")) {
    md->get_enum<Mode>("mode", c.mediator.mode, mode_names());
    md->get("autonomy_weight", c.mediator.autonomy_weight, Range{0.0, 1.0});
    md->get("override", c.mediator.override_on);
    md->get("idle_operator_full_autonomy", c.mediator.idle_operator_full_autonomy);
    if (auto ev = md->map("evaluator")) {
      auto& e = c.mediator.evaluator;
      ev->get("enabled", e.enabled);
      ev->get("horizon_s", e.horizon_s, Range{0.05, 10.0, "s"});
      ev->get("samples", e.samples, IntRange{1, 16});
      ev->get("clearance_m", e.clearance_m, Range{0.0, 5.0, "m"});
      ev->get("obstacle_factor", e.obstacle_factor, Range{0.01, 1.0});
      ev->get("away_factor", e.away_factor, Range{0.01, 1.0});
      ev->get("tolerance_m", e.tolerance_m, Range{0.0, 1.0, "m"});
    }
  }
  if (auto t = m.map("teleop")) {
    t->get("joystick_timeout_s", c.teleop.joystick_timeout_s, Range{0.01, 60.0, "s"});
    t->get("joystick_gain", c.teleop.joystick_gain, Range{0.0, 1000.0});
    t->get("waypoint_gain", c.teleop.waypoint_gain, Range{0.0, 1000.0});
    t->get("waypoint_reached_m", c.teleop.waypoint_reached_m, Range{0.01, 5.0, "m"});
    t->get("waypoint_slow_radius_m", c.teleop.waypoint_slow_radius_m, Range{0.0, 10.0, "m"});
    t->get("max_waypoints", c.teleop.max_waypoints, IntRange{1, 100000});
  }
  if (auto p = m.map("perception")) {
    auto& pc = c.perception;
    p->get("identify_range_m", pc.identify_range_m, Range{0.0, 100.0, "m"});
    p->get("classify_range_m", pc.classify_range_m, Range{0.0, 100.0, "m"});
    p->get("duplicate_threshold_m", pc.duplicate_threshold_m, Range{0.0, 10.0, "m"});
    p->get("registry_match_m", pc.registry_match_m, Range{0.0, 10.0, "m"});
    p->get("camera_fov_deg", pc.camera_fov_deg, Range{1.0, 360.0, "deg"});
    p->get("landmark_revisit_s", pc.landmark_revisit_s, Range{0.0, 3600.0, "s"});
    p->get("max_victims", pc.max_victims, IntRange{1, 100000});
    p->get("max_landmarks", pc.max_landmarks, IntRange{1, 100000});
    if (pc.classify_range_m > pc.identify_range_m)
      p->error("classify_range_m", "the robot's classification range (" + format_number(pc.classify_range_m) +
                                       " m) cannot exceed the identification range (" +
                                       format_number(pc.identify_range_m) + " m)");
  }
  if (auto f = m.map("fsm")) {
    f->get("approach_behaviour", c.fsm.approach_behaviour);
    f->get("seen_within_s", c.fsm.seen_within_s, Range{0.0, 3600.0, "s"});
    f->get("lost_after_s", c.fsm.lost_after_s, Range{0.1, 3600.0, "s"});
    f->get("approach_timeout_s", c.fsm.approach_timeout_s, Range{0.1, 36000.0, "s"});
    f->get("progress_m", c.fsm.progress_m, Range{0.0, 100.0, "m"});
  }
  if (auto e = m.map("explore")) {
    auto& x = c.explore;
    e->get("frontiers", x.frontiers);
    e->get("search_cell_m", x.search_cell_m, Range{0.05, 5.0, "m"});
    e->get("search_range_m", x.search_range_m, Range{0.1, 100.0, "m"});
    e->get("min_goal_distance_m", x.min_goal_distance_m, Range{0.0, 100.0, "m"});
    e->get("turn_cost_m_per_rad", x.turn_cost_m_per_rad, Range{0.0, 100.0, "m/rad"});
    e->get("reselect_s", x.reselect_s, Range{0.1, 3600.0, "s"});
    e->get("progress_timeout_s", x.progress_timeout_s, Range{0.5, 3600.0, "s"});
    e->get("progress_m", x.progress_m, Range{0.0, 100.0, "m"});
    e->get("blacklist_radius_m", x.blacklist_radius_m, Range{0.0, 100.0, "m"});
  }
  if (auto mp = m.map("map")) {
    auto& mc = c.map;
    mp->get("resolution_m", mc.resolution_m, Range{0.005, 5.0, "m"});
    mp->get("hit_increment", mc.hit_increment, IntRange{1, 21});
    mp->get("black_threshold", mc.black_threshold, IntRange{1, 21});
    mp->get("width_m", mc.width_m, Range{0.0, 100000.0, "m"});
    mp->get("height_m", mc.height_m, Range{0.0, 100000.0, "m"});
    mp->get("origin_x_m", mc.origin_x_m, Range{-100000.0, 100000.0, "m"});
    mp->get("origin_y_m", mc.origin_y_m, Range{-100000.0, 100000.0, "m"});
    mp->get("margin_m", mc.margin_m, Range{0.0, 100.0, "m"});
    mp->get("publish_every_ticks", mc.publish_every_ticks, IntRange{1, 100000});
    mp->get("snapshot_period_s", mc.snapshot_period_s, Range{0.1, 36000.0, "s"});
    if ((mc.width_m > 0.0) != (mc.height_m > 0.0))
      mp->error("width_m", "give both width_m and height_m (an explicit extent) or neither (the announced arena)");
    const double w = mc.width_m > 0 ? mc.width_m : 1000.0, h = mc.height_m > 0 ? mc.height_m : 1000.0;
    if (w / mc.resolution_m * h / mc.resolution_m > 4.0e8)
      mp->error("resolution_m", "a " + format_number(w) + " x " + format_number(h) + " m map at " +
                                    format_number(mc.resolution_m) + " m cells is too large (at most 4e8 cells)");
  }
  if (auto d = m.map("drive")) {
    d->get_enum("speed", c.drive.speed, {{"cosine", DriveSpeed::kCosine}, {"magnitude", DriveSpeed::kMagnitude}});
    d->get("max_linear", c.drive.max_linear, Range{0.0, 20.0, "m/s"});
    d->get("max_angular", c.drive.max_angular, Range{0.0, 50.0, "rad/s"});
    d->get("full_speed_magnitude", c.drive.full_speed_magnitude, Range{0.001, 100000.0});
    d->get("turn_hysteresis_deg", c.drive.turn_hysteresis_deg, Range{0.0, 90.0, "deg"});
  }
  if (auto pb = m.map("publish")) {
    pb->get("status_every_ticks", c.publish.status_every_ticks, IntRange{1, 100000});
    pb->get("candidates_every_ticks", c.publish.candidates_every_ticks, IntRange{1, static_cast<int>(lockstep::kRegistryDelayTicks)});
    pb->get("lockstep_wait_for_bridge", c.publish.lockstep_wait_for_bridge);
    pb->get("status_on_stop", c.publish.status_on_stop);
    pb->get_enum<CandidatesStream>("candidates", c.publish.candidates,
                                   {{"per_robot", CandidatesStream::kPerRobot},
                                    {"batch", CandidatesStream::kBatch},
                                    {"both", CandidatesStream::kBoth}});
  }
  m.get("sensor_timeout_s", c.sensor_timeout_s, Range{0.01, 60.0, "s"});
  int seed = static_cast<int>(c.seed);
  m.get("seed", seed, IntRange{0, 2147483647});
  c.seed = static_cast<std::uint64_t>(seed);
  m.get("robots_per_process", c.robots_per_process, IntRange{1, 100000});

  // The behaviours as the controller will hold them: built-ins, replaced or extended by the profile's.
  std::vector<BehaviourConfig> all = builtin_behaviours();
  for (const auto& b : c.behaviours) {
    auto it = std::find_if(all.begin(), all.end(), [&](const auto& x) { return x.name == b.name; });
    if (it != all.end())
      *it = b;
    else
      all.push_back(b);
  }
  std::string defined;
  for (const auto& b : all) defined += (defined.empty() ? "" : ", ") + b.name;
  auto has = [&](const std::string& n) {
    return std::any_of(all.begin(), all.end(), [&](const auto& b) { return b.name == n; });
  };
  bool named_ok = true;
  if (!has(c.active_behaviour)) {
    m.error("active_behaviour", "behaviour '" + c.active_behaviour + "' is not defined (defined: " + defined + ")");
    named_ok = false;
  }
  if (!has(c.fsm.approach_behaviour)) {
    m.error("fsm", "the FSM's approach behaviour '" + c.fsm.approach_behaviour + "' is not defined (defined: " +
                       defined + ")");
    named_ok = false;
  }
  // Whole-set rules (duplicates, sizes) once the schemas themselves read cleanly.
  if (!named_ok || !m.errors().empty()) return;
  for (const auto& problem : BehaviourSet::check(all, c.active_behaviour, {c.fsm.approach_behaviour}))
    m.error("behaviours", problem);
}

}  // namespace usar::controller
