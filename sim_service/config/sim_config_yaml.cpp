#include "sim_service/config/sim_config_yaml.h"

#include <filesystem>

namespace usar::sim {

using config::IntRange;
using config::MapReader;
using config::Range;

void read_generator_config(MapReader& m, GeneratorConfig& g) {
  int seed = static_cast<int>(g.seed);
  m.get("seed", seed, IntRange{0, 2147483647});
  g.seed = static_cast<std::uint32_t>(seed);
  m.get("width_m", g.width_m, Range{2.0, 1000.0, "m"});
  m.get("height_m", g.height_m, Range{2.0, 1000.0, "m"});
  m.get("obstacle_coverage", g.obstacle_coverage, Range{0.0, 0.5});
  m.get("max_voids", g.max_voids, IntRange{0, 20});
  m.get("real_victims", g.real_victims, IntRange{0, 10000});
  m.get("negative_victims", g.negative_victims, IntRange{0, 10000});
  m.get("robots", g.robots, IntRange{1, 10000});
  m.get("obstacle_size_m", g.obstacle_size_m, Range{0.05, 10.0, "m"});
  m.get("void_min_m", g.void_min_m, Range{0.5, 50.0, "m"});
  m.get("void_max_m", g.void_max_m, Range{0.5, 50.0, "m"});
  m.get("void_min_openings", g.void_min_openings, IntRange{1, 8});
  m.get("void_max_openings", g.void_max_openings, IntRange{1, 8});
  m.get("void_opening_max_obstacles", g.void_opening_max_obstacles, IntRange{1, 20});
  m.get("spacing_obstacle_void_m", g.spacing_obstacle_void_m, Range{0.0, 50.0, "m"});
  m.get("spacing_obstacle_obstacle_m", g.spacing_obstacle_obstacle_m, Range{0.0, 50.0, "m"});
  m.get("spacing_victim_obstacle_m", g.spacing_victim_obstacle_m, Range{0.0, 50.0, "m"});
  m.get("spacing_victim_victim_m", g.spacing_victim_victim_m, Range{0.0, 50.0, "m"});
  m.get("spacing_robot_obstacle_m", g.spacing_robot_obstacle_m, Range{0.0, 50.0, "m"});
  m.get("spacing_robot_robot_m", g.spacing_robot_robot_m, Range{0.0, 50.0, "m"});
  m.get("coverage_tolerance", g.coverage_tolerance, Range{0.0001, 0.1});
  if (g.void_min_m > g.void_max_m)
    m.error("void_min_m", "void_min_m (" + format_number(g.void_min_m) + ") is larger than void_max_m (" +
                              format_number(g.void_max_m) + ")");
  if (g.void_min_openings > g.void_max_openings)
    m.error("void_min_openings", "void_min_openings (" + std::to_string(g.void_min_openings) +
                                     ") is larger than void_max_openings (" + std::to_string(g.void_max_openings) + ")");
}

void read_difficulty_config(MapReader& m, DifficultyConfig& d) {
  m.get("cell_m", d.cell_m, Range{0.01, 1.0, "m"});
  m.get("clearance_m", d.clearance_m, Range{0.0, 5.0, "m"});
  m.get("influence_m", d.influence_m, Range{0.01, 20.0, "m"});
  m.get("repulsion_gain", d.repulsion_gain, Range{0.0, 100.0});
  m.get("goal_radius_m", d.goal_radius_m, Range{0.0, 10.0, "m"});
  m.get("merge_m", d.merge_m, Range{0.0, 10.0, "m"});
  m.get("narrow_min_m", d.narrow_min_m, Range{0.0, 10.0, "m"});
  m.get("narrow_max_m", d.narrow_max_m, Range{0.0, 10.0, "m"});
  m.get("narrow_link_m", d.narrow_link_m, Range{0.0, 10.0, "m"});
  m.get("cluster_cell_m", d.cluster_cell_m, Range{0.5, 100.0, "m"});
  if (d.narrow_min_m >= d.narrow_max_m)
    m.error("narrow_min_m", "narrow_min_m (" + format_number(d.narrow_min_m) + ") must be below narrow_max_m (" +
                                format_number(d.narrow_max_m) + ")");
}

void read_world_config(MapReader& m, WorldConfig& w, const std::string& profile_dir) {
  m.get_enum<WorldSource>("source", w.source, {{"generate", WorldSource::kGenerate}, {"file", WorldSource::kFile}});
  if (m.has("file")) {
    m.get("file", w.file);
    if (!w.file.empty() && !std::filesystem::path(w.file).is_absolute())
      w.file = (std::filesystem::path(profile_dir) / w.file).lexically_normal().string();
  }
  if (auto g = m.map("generator")) read_generator_config(*g, w.generator);
  if (auto d = m.map("difficulty")) read_difficulty_config(*d, w.difficulty);
  // `world.robots` is the short form of `world.generator.robots`.
  m.get("robots", w.generator.robots, IntRange{1, 10000});
  m.get("camera_occluded_by_obstacles", w.camera_occluded_by_obstacles);
  if (w.source == WorldSource::kFile) {
    if (w.file.empty())
      m.error("file", "source is 'file' but no world file is given (world.file: path/to/world.yaml)");
    else if (std::error_code ec; !std::filesystem::exists(w.file, ec))
      m.error("file", "world file '" + w.file + "' does not exist" + (ec ? " (" + ec.message() + ")" : std::string()));
  }
}

void read_sim_config(MapReader& m, SimConfig& s) {
  if (auto c = m.map("clock")) {
    c->get_enum<ClockMode>("mode", s.clock.mode, {{"real_time", ClockMode::kRealTime}, {"lockstep", ClockMode::kLockstep}});
    c->get("speed", s.clock.speed, Range{0.01, 100000.0});
    c->get("tick_s", s.clock.tick_s, Range{0.001, 10.0, "s"});
    c->get("lockstep_timeout_s", s.clock.lockstep_timeout_s, Range{0.001, 600.0, "s"});
    c->get("lockstep_wedged_s", s.clock.lockstep_wedged_s, Range{1.0, 86400.0, "s"});
    if (s.clock.lockstep_wedged_s <= s.clock.lockstep_timeout_s)
      c->error("lockstep_wedged_s", "must be longer than lockstep_timeout_s (" +
                                        format_number(s.clock.lockstep_timeout_s) + " s)");
    c->get("lockstep_truth_readers", s.clock.lockstep_truth_readers, IntRange{0, 1000});
    c->get("lockstep_operators", s.clock.lockstep_operators, IntRange{0, 16});
    c->get("lockstep_operator_every_ticks", s.clock.lockstep_operator_every_ticks, IntRange{1, 600});
    c->get("lockstep_digest_dir", s.clock.lockstep_digest_dir);
    c->get("physics_substeps", s.clock.physics_substeps, IntRange{1, 100});
    c->get("max_duration_s", s.clock.max_duration_s, Range{0.0, 1e9, "s"});
  }
  if (auto p = m.map("publish")) {
    p->get("clock_every_ticks", s.publish.clock_every_ticks, IntRange{1, 10});
    p->get("state_every_ticks", s.publish.state_every_ticks, IntRange{1, 10});
    p->get("state_on_change", s.publish.state_on_change);
    p->get_enum<RobotStatesStream>("robot_states", s.publish.robot_states,
                                   {{"per_robot", RobotStatesStream::kPerRobot},
                                    {"batch", RobotStatesStream::kBatch},
                                    {"both", RobotStatesStream::kBoth}});
  }
  if (auto r = m.map("robot")) {
    r->get("size_m", s.robot.size_m, Range{0.05, 5.0, "m"});
    r->get("max_linear", s.robot.max_linear, Range{0.01, 20.0, "m/s"});
    r->get("max_angular", s.robot.max_angular, Range{0.01, 50.0, "rad/s"});
    r->get("max_linear_accel", s.robot.max_linear_accel, Range{0.01, 100.0, "m/s^2"});
    r->get("max_angular_accel", s.robot.max_angular_accel, Range{0.01, 500.0, "rad/s^2"});
    r->get("mass_kg", s.robot.mass_kg, Range{0.1, 10000.0, "kg"});
  }
  if (auto l = m.map("laser")) {
    l->get("fov_deg", s.laser.fov_deg, Range{1.0, 360.0, "deg"});
    l->get("beams", s.laser.beams, IntRange{1, 10000});
    l->get("range_m", s.laser.range_m, Range{0.1, 100.0, "m"});
    l->get("range_min_m", s.laser.range_min_m, Range{0.0, 10.0, "m"});
    l->get("noise_sd_m", s.laser.noise_sd_m, Range{0.0, 1.0, "m"});
    if (s.laser.range_min_m >= s.laser.range_m)
      l->error("range_min_m", "must be below range_m (" + format_number(s.laser.range_m) + " m)");
  }
  if (auto c = m.map("camera")) {
    c->get("fov_deg", s.camera.fov_deg, Range{1.0, 360.0, "deg"});
    c->get("range_m", s.camera.range_m, Range{0.1, 100.0, "m"});
    c->get("identify_range_m", s.camera.identify_range_m, Range{0.0, 100.0, "m"});
  }
  if (auto f = m.map("fiducial")) {
    f->get("range_m", s.fiducial.range_m, Range{0.0, 100.0, "m"});
    f->get("fov_deg", s.fiducial.fov_deg, Range{1.0, 360.0, "deg"});
  }
  if (auto o = m.map("odometry")) {
    o->get("drift", s.odometry.drift);
    o->get("linear_noise_per_m", s.odometry.linear_noise_per_m, Range{0.0, 1.0});
    o->get("angular_noise_per_rad", s.odometry.angular_noise_per_rad, Range{0.0, 1.0});
  }
  m.get_enum<RayBackend>("rays", s.rays, {{"grid", RayBackend::kGrid}, {"bullet", RayBackend::kBullet}});
  m.get_enum<ContactModel>("contact", s.contact, {{"bullet", ContactModel::kBullet}, {"stall", ContactModel::kStall}});
  m.get("command_timeout_s", s.command_timeout_s, Range{0.01, 60.0, "s"});
  int seed = static_cast<int>(s.noise_seed);
  m.get("noise_seed", seed, IntRange{0, 2147483647});
  s.noise_seed = static_cast<std::uint64_t>(seed);
}

}  // namespace usar::sim
