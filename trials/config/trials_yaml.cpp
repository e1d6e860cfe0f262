#include "trials/config/trials_yaml.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "common/config/yaml_reader.h"

namespace usar::trials {

using config::IntRange;
using config::MapReader;
using config::Range;

namespace {

MapReader open_map(const std::string& file, YAML::Node& node, config::Errors& errors) {
  node = config::load_file(file);  // throws ConfigError with file:line for syntax errors
  if (!node.IsMap()) throw config::ConfigError(file + ": expected a YAML mapping");
  return MapReader(node, file, "", errors);
}

const std::vector<std::pair<std::string, ControlSystem>>& system_names() {
  static const std::vector<std::pair<std::string, ControlSystem>> kNames = {
      {"autonomous", ControlSystem::kAutonomous},
      {"teleoperated", ControlSystem::kTeleoperated},
      {"blending", ControlSystem::kBlending}};
  return kNames;
}

}  // namespace

ControlSystem parse_control_system(const std::string& name) {
  for (const auto& [n, v] : system_names())
    if (n == name) return v;
  throw config::ConfigError("unknown control system '" + name + "' (allowed: autonomous, teleoperated, blending)");
}

OperatorProfile load_operator_profile(const std::string& file) {
  YAML::Node node;
  config::Errors errors;
  OperatorProfile p;
  {
    MapReader m = open_map(file, node, errors);
    m.get_enum("policy", p.policy, {{"teleoperated", Policy::kTeleoperated}, {"blending", Policy::kBlending}});
    m.get("operator_id", p.operator_id);
    if (p.operator_id.empty() || p.operator_id.size() > 64) m.error("operator_id", "must be 1-64 characters");
    m.get("reaction_delay_s", p.reaction_delay_s, Range{0.0, 60.0, "s"});
    m.get("max_interactions_per_minute", p.max_interactions_per_minute, IntRange{1, 600});
    m.get("click_sd_m", p.click_sd_m, Range{0.0, 2.0, "m"});
    m.get("dwell_s", p.dwell_s, Range{1.0, 600.0, "s"});
    m.get("max_leg_m", p.max_leg_m, Range{0.2, 50.0, "m"});
    m.get("look_around_s", p.look_around_s, Range{0.0, 60.0, "s"});
    m.get("max_route_waypoints", p.max_route_waypoints, IntRange{1, 50});
    m.get("stuck_escape_m", p.stuck_escape_m, Range{0.2, 10.0, "m"});
    m.get("escape_reverse_s", p.escape_reverse_s, Range{0.0, 10.0, "s"});
    m.get("escape_timeout_s", p.escape_timeout_s, Range{1.0, 600.0, "s"});
    m.get("give_up_s", p.give_up_s, Range{0.0, 3600.0, "s"});
    m.get("label_range_m", p.label_range_m, Range{0.5, 10.0, "m"});
    m.get("no_progress_s", p.no_progress_s, Range{1.0, 600.0, "s"});
    m.get("grid_cell_m", p.grid_cell_m, Range{0.05, 1.0, "m"});
    m.get("inflation_m", p.inflation_m, Range{0.0, 2.0, "m"});
    m.get("camera_fov_deg", p.camera_fov_deg, Range{1.0, 360.0, "deg"});
    m.get("search_range_m", p.search_range_m, Range{0.1, 20.0, "m"});
    m.get("decision_period_s", p.decision_period_s, Range{0.1, 60.0, "s"});
    m.get("region_destinations", p.region_destinations);
    m.get("attend_stalled", p.attend_stalled);
    m.get("squeeze_inflation_m", p.squeeze_inflation_m, Range{0.0, 2.0, "m"});
    m.get("guide_idle_s", p.guide_idle_s, Range{1.0, 3600.0, "s"});
    m.get("guide_period_s", p.guide_period_s, Range{1.0, 3600.0, "s"});
    m.get("guide_searched_out", p.guide_searched_out);
    m.get("guide_open_worlds", p.guide_open_worlds);
    m.get("guide_low_yield_m2", p.guide_low_yield_m2, Range{0.0, 1000.0, "m^2"});
    m.get("guide_timeout_s", p.guide_timeout_s, Range{0.0, 3600.0, "s"});
    m.get("dense_fraction", p.dense_fraction, Range{0.0, 1.0});
    m.get("dense_min_explored_m2", p.dense_min_explored_m2, Range{0.0, 1e6, "m^2"});
    m.get("dense_avoid_gain", p.dense_avoid_gain, Range{0.0, 1000.0});
    m.get("dense_avoid_influence_m", p.dense_avoid_influence_m, Range{0.05, 20.0, "m"});
    m.get("dense_noise_gain", p.dense_noise_gain, Range{0.0, 1000.0});
    m.get("wall_hits", p.wall_hits, IntRange{1, 1000});
    m.get("careful_gain_factor", p.careful_gain_factor, Range{1.0, 10.0});
    m.get("max_avoid_gain", p.max_avoid_gain, Range{0.0, 1000.0});
    unsigned seed = static_cast<unsigned>(p.seed);
    m.get("seed", seed);
    p.seed = seed;
    m.finish();
  }
  errors.throw_if_any("operator profile");
  return p;
}

StudyConfig load_study(const std::string& file) {
  YAML::Node node;
  config::Errors errors;
  StudyConfig s;
  s.name = std::filesystem::path(file).stem().string();
  {
    MapReader m = open_map(file, node, errors);
    m.get("description", s.description);
    m.get("coverage_levels", s.coverage_levels, Range{0.0, 0.4});
    if (s.coverage_levels.empty()) m.error("coverage_levels", "needs at least one level");
    m.get("worlds_per_level", s.worlds_per_level, IntRange{1, 100});
    m.get("candidates_per_level", s.candidates_per_level, IntRange{1, 1000});
    m.get("first_seed", s.first_seed, IntRange{0, 2000000000});
    m.get("selection_band", s.selection_band, IntRange{0, 100});
    std::vector<std::string> systems;
    if (m.has("control_systems")) {
      m.get("control_systems", systems);
      s.control_systems.clear();
      for (const auto& n : systems) {
        bool known = false;
        for (const auto& [name, v] : system_names())
          if (name == n) {
            s.control_systems.push_back(v);
            known = true;
          }
        if (!known) m.error("control_systems", "'" + n + "' is not allowed (allowed: autonomous, teleoperated, blending)");
      }
      if (s.control_systems.empty()) m.error("control_systems", "needs at least one control system");
    }
    std::vector<double> robots;
    if (m.has("robots")) {
      m.get("robots", robots, Range{1, 64});
      s.robots.clear();
      for (double r : robots) {
        if (r != static_cast<int>(r)) m.error("robots", "fleet sizes must be whole numbers");
        s.robots.push_back(static_cast<int>(r));
      }
      if (s.robots.empty()) m.error("robots", "needs at least one fleet size");
    }
    m.get("real_victims", s.real_victims, IntRange{0, 100});
    m.get("negative_victims", s.negative_victims, IntRange{0, 100});
    m.get("arena_scales_with_robots", s.arena_scales_with_robots);
    std::vector<double> seeds;
    if (m.has("run_seeds")) {
      m.get("run_seeds", seeds, Range{0, 2000000000});
      s.run_seeds.clear();
      for (double v : seeds) s.run_seeds.push_back(static_cast<std::uint32_t>(v));
      if (s.run_seeds.empty()) m.error("run_seeds", "needs at least one seed");
    }
    std::vector<double> noise;
    if (m.has("laser_noise_sd_m")) {
      m.get("laser_noise_sd_m", noise, Range{0.0, 1.0, "m"});
      s.laser_noise_sd_m = noise;
      if (s.laser_noise_sd_m.empty()) m.error("laser_noise_sd_m", "needs at least one value (0 = exact)");
    }
    m.get("duration_s", s.duration_s, Range{10.0, 36000.0, "s"});
    m.get("sample_period_s", s.sample_period_s, Range{1.0, 3600.0, "s"});
    m.get("halt_coverage_5", s.halt_coverage_low, Range{0.0, 1.0});
    m.get("halt_coverage", s.halt_coverage, Range{0.0, 1.0});
    m.get("parallel", s.parallel, IntRange{1, 16});
    m.get("trial_timeout_s", s.trial_timeout_s, Range{10.0, 36000.0, "s"});
    m.get("operator", s.operator_file);
    m.get("profile", s.profile);
    m.finish();
  }
  errors.throw_if_any("study");
  if (!s.operator_file.empty() && std::filesystem::path(s.operator_file).is_relative())
    s.operator_file = (std::filesystem::path(file).parent_path() / s.operator_file).string();
  return s;
}

}  // namespace usar::trials

namespace usar::trials {

std::string trial_layer_yaml(const TrialLayer& l, const std::string& extends) {
  const bool operators = l.system != ControlSystem::kAutonomous;
  YAML::Emitter y;
  y.SetDoublePrecision(17);  // the noise exactly as the study gave it
  y << YAML::BeginMap << YAML::Key << "extends" << YAML::Value << extends;
  y << YAML::Key << "dds" << YAML::Value << YAML::BeginMap << YAML::Key << "domain" << YAML::Value << l.domain
    // Every process of a trial is on this host and none restarts: shared memory
    // carries the data (UDP stays for discovery), which halves the syscall load. Under DDS
    // Security UDP only: its protection of shared memory is not tested (docs/security.md).
    << YAML::Key << "transport" << YAML::Value << (l.security_dir.empty() ? "udp+shm" : "udp");
  if (!l.security_dir.empty())
    y << YAML::Key << "security" << YAML::Value << YAML::BeginMap << YAML::Key << "dir" << YAML::Value << l.security_dir
      << YAML::EndMap;
  y << YAML::EndMap;
  y << YAML::Key << "world" << YAML::Value << YAML::BeginMap << YAML::Key << "source" << YAML::Value << "file"
    << YAML::Key << "file" << YAML::Value << l.world_file << YAML::Key << "generator" << YAML::Value << YAML::BeginMap
    << YAML::Key << "robots" << YAML::Value << l.robots << YAML::EndMap << YAML::EndMap;
  y << YAML::Key << "sim" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "laser" << YAML::Value << YAML::BeginMap << YAML::Key << "noise_sd_m" << YAML::Value
    << l.laser_noise_sd_m << YAML::EndMap << YAML::Key << "noise_seed" << YAML::Value << l.seed;
  // The recorder sees every tick from the first. The simulated operator is in the lockstep:
  // the sim waits for it at each of its decision ticks, so it decides on the same view and
  // its commands apply at the same tick in every run (docs/trials.md, "Reproducibility").
  y << YAML::Key << "clock" << YAML::Value << YAML::BeginMap << YAML::Key << "lockstep_truth_readers" << YAML::Value
    << 1 << YAML::Key << "lockstep_operators" << YAML::Value << (operators ? 1 : 0) << YAML::Key
    << "lockstep_operator_every_ticks" << YAML::Value << l.operator_every_ticks;
  if (!l.digest_dir.empty()) y << YAML::Key << "lockstep_digest_dir" << YAML::Value << l.digest_dir;
  y << YAML::EndMap;
  // The clock (to 3 or 4 processes) and the sim's actuator states (to the intervention
  // service) at 2 Hz instead of 10: the operator decides every 0.5 s, the bridge's console
  // cadences are 2-5 Hz, frames carry the time, and a safe stop is still sent at once.
  // States at exactly those ticks (not also at once on a stop): in lockstep the intervention
  // service then knows which ticks carry one, and takes them in tick order.
  y << YAML::Key << "publish" << YAML::Value << YAML::BeginMap << YAML::Key << "clock_every_ticks" << YAML::Value << 5
    << YAML::Key << "state_every_ticks" << YAML::Value << 5 << YAML::Key << "state_on_change" << YAML::Value << false
    << YAML::EndMap << YAML::EndMap;
  // Status at the operator's decision period and victim candidates at 5 Hz instead of 10: each
  // reaches three or two processes, and per-sample delivery is most of a trial's CPU
  // (docs/trials.md, "Results of the full study"). The operator needs every robot's status of
  // each decision tick, the intervention service takes only the mode from status, metrics come
  // from ground truth; status only at those ticks (not also on a stop), and the bridge sees
  // every candidate from the first tick.
  y << YAML::Key << "controller" << YAML::Value << YAML::BeginMap << YAML::Key << "mediator" << YAML::Value
    << YAML::BeginMap << YAML::Key << "mode" << YAML::Value << mediator_mode(l.system) << YAML::EndMap << YAML::Key
    << "robots_per_process" << YAML::Value << l.robots << YAML::Key << "publish" << YAML::Value << YAML::BeginMap
    << YAML::Key << "status_every_ticks" << YAML::Value << l.operator_every_ticks << YAML::Key
    << "candidates_every_ticks" << YAML::Value << 2 << YAML::Key << "lockstep_wait_for_bridge" << YAML::Value << true
    << YAML::Key << "status_on_stop" << YAML::Value << false << YAML::EndMap << YAML::EndMap;
  y << YAML::Key << "hmi" << YAML::Value << YAML::BeginMap << YAML::Key << "foxglove" << YAML::Value << YAML::BeginMap
    << YAML::Key << "enabled" << YAML::Value << false << YAML::EndMap << YAML::Key << "http" << YAML::Value
    << YAML::BeginMap << YAML::Key << "enabled" << YAML::Value << false << YAML::EndMap << YAML::Key
    << "status_print_period_s" << YAML::Value << 0 << YAML::EndMap;
  y << YAML::Key << "intervention" << YAML::Value << YAML::BeginMap << YAML::Key << "journal_sync" << YAML::Value
    << false << YAML::EndMap;
  y << YAML::Key << "qos" << YAML::Value << YAML::BeginMap << YAML::Key << "state" << YAML::Value << YAML::BeginMap
    << YAML::Key << "history" << YAML::Value << 100 << YAML::EndMap << YAML::EndMap;
  y << YAML::EndMap;
  if (!y.good()) throw std::runtime_error("trial layer: " + y.GetLastError());
  return std::string(y.c_str()) + "\n";
}

namespace {

void write_text(const std::string& file, const std::string& text) {
  std::ofstream o(file);
  o << text;
  if (!o) throw std::runtime_error("could not write " + file);
}

}  // namespace

void write_trial_layer(const TrialLayer& layer, const std::string& extends, const std::string& file) {
  write_text(file, trial_layer_yaml(layer, extends));
}

void write_operator_stats(const OperatorStats& s, const std::string& file) {
  YAML::Emitter y;
  y << YAML::BeginMap << YAML::Key << "commands" << YAML::Value << s.commands << YAML::Key << "accepted"
    << YAML::Value << s.accepted << YAML::Key << "rejected" << YAML::Value << s.rejected << YAML::Key
    << "incomplete_views" << YAML::Value << s.incomplete_views << YAML::Key << "unanswered" << YAML::Value
    << s.unanswered << YAML::Key << "activity" << YAML::Value << YAML::BeginMap << YAML::Key << "stuck_answered"
    << YAML::Value << s.activity.stuck_answered << YAML::Key << "confused_answered" << YAML::Value
    << s.activity.confused_answered << YAML::Key << "guidance_routes" << YAML::Value << s.activity.guidance_routes
    << YAML::Key << "tuning_commands" << YAML::Value << s.activity.tuning_commands << YAML::Key << "replans"
    << YAML::Value << s.activity.replans << YAML::Key << "routes" << YAML::Value << s.activity.routes << YAML::Key
    << "stuck_alerts_seen" << YAML::Value << s.activity.stuck_alerts_seen << YAML::Key << "freed" << YAML::Value
    << s.activity.freed << YAML::Key << "median_free_s" << YAML::Value << s.activity.median_free_s;
  const OperatorLoadSummary& l = s.activity.load;
  y << YAML::Key << "load" << YAML::Value << YAML::BeginMap << YAML::Key << "help_alerts" << YAML::Value
    << l.help_alerts << YAML::Key << "answered" << YAML::Value << l.answered << YAML::Key << "cleared_first"
    << YAML::Value << l.cleared_first << YAML::Key << "open_at_end" << YAML::Value << l.open_at_end << YAML::Key
    << "wait_median_s" << YAML::Value << l.wait_median_s << YAML::Key << "wait_p90_s" << YAML::Value << l.wait_p90_s
    << YAML::Key << "neglect_mean_s" << YAML::Value << l.neglect_mean_s << YAML::Key << "neglect_max_s"
    << YAML::Value << l.neglect_max_s << YAML::EndMap << YAML::EndMap << YAML::EndMap;
  write_text(file, std::string(y.c_str()) + "\n");
}

OperatorStats load_operator_stats(const std::string& file) {
  YAML::Node node;
  config::Errors errors;
  OperatorStats s;
  {
    MapReader m = open_map(file, node, errors);
    auto get = [&](const char* key, std::uint64_t& out) {
      unsigned v = 0;
      m.get(key, v);
      out = v;
    };
    get("commands", s.commands);
    get("accepted", s.accepted);
    get("rejected", s.rejected);
    get("incomplete_views", s.incomplete_views);
    get("unanswered", s.unanswered);
    if (auto a = m.map("activity")) {
      auto get_a = [&](const char* key, std::uint64_t& out) {
        unsigned v = 0;
        a->get(key, v);
        out = v;
      };
      get_a("stuck_answered", s.activity.stuck_answered);
      get_a("confused_answered", s.activity.confused_answered);
      get_a("guidance_routes", s.activity.guidance_routes);
      get_a("tuning_commands", s.activity.tuning_commands);
      get_a("replans", s.activity.replans);
      get_a("routes", s.activity.routes);
      get_a("stuck_alerts_seen", s.activity.stuck_alerts_seen);
      get_a("freed", s.activity.freed);
      a->get("median_free_s", s.activity.median_free_s, Range{0.0, 1e9, "s"});
      if (auto l = a->map("load")) {
        OperatorLoadSummary& o = s.activity.load;
        auto get_l = [&](const char* key, std::uint64_t& out) {
          unsigned v = 0;
          l->get(key, v);
          out = v;
        };
        get_l("help_alerts", o.help_alerts);
        get_l("answered", o.answered);
        get_l("cleared_first", o.cleared_first);
        get_l("open_at_end", o.open_at_end);
        l->get("wait_median_s", o.wait_median_s, Range{0.0, 1e9, "s"});
        l->get("wait_p90_s", o.wait_p90_s, Range{0.0, 1e9, "s"});
        l->get("neglect_mean_s", o.neglect_mean_s, Range{0.0, 1e9, "s"});
        l->get("neglect_max_s", o.neglect_max_s, Range{0.0, 1e9, "s"});
      }
    }
    m.finish();
  }
  errors.throw_if_any("operator stats");
  return s;
}

}  // namespace usar::trials
