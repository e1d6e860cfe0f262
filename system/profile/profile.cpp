#include "system/profile/profile.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "common/config/yaml_reader.h"
#include "common/core/params.h"
#include "common/core/rtps_ports.h"
#include "common/journal/mission.h"
#include "hmi_bridge/config/bridge_config_yaml.h"
#include "intervention/config/intervention_config_yaml.h"
#include "intervention/core/recogniser_types.h"
#include "robot_controller/config/controller_config_yaml.h"
#include "sim_service/config/sim_config_yaml.h"
#include "sim_service/config/world_yaml.h"

#ifndef USAR_SOURCE_CONFIG_DIR
#define USAR_SOURCE_CONFIG_DIR "config"
#endif

namespace usar {

using config::ConfigError;
using config::Errors;
using config::IntRange;
using config::MapReader;
using config::Range;

std::vector<std::string> Profile::robot_ids() const {
  std::vector<std::string> ids;
  if (world.source == sim::WorldSource::kFile && !world.file.empty()) {
    for (const auto& r : sim::load_world(world.file).robots) ids.push_back(r.id);
    return ids;
  }
  for (int i = 1; i <= world.generator.robots; ++i) ids.push_back("robot_" + std::to_string(i));
  return ids;
}

std::string Profile::world_identity() const {
  std::ostringstream w;
  w.precision(17);
  if (world.source == sim::WorldSource::kFile) {
    std::ifstream f(world.file, std::ios::binary);
    w << "file\n" << f.rdbuf();
  } else {
    const sim::GeneratorConfig& g = world.generator;
    w << "generate\n"
      << g.seed << ' ' << g.width_m << ' ' << g.height_m << ' ' << g.obstacle_coverage << ' ' << g.max_voids << ' '
      << g.real_victims << ' ' << g.negative_victims << ' ' << g.robots << ' ' << g.obstacle_size_m << ' '
      << g.void_min_m << ' ' << g.void_max_m << ' ' << g.void_min_openings << ' ' << g.void_max_openings << ' '
      << g.void_opening_max_obstacles << ' ' << g.spacing_obstacle_void_m << ' ' << g.spacing_obstacle_obstacle_m
      << ' ' << g.spacing_victim_obstacle_m << ' ' << g.spacing_victim_victim_m << ' ' << g.spacing_robot_obstacle_m
      << ' ' << g.spacing_robot_robot_m << ' ' << g.coverage_tolerance;
  }
  w << "\nrobots";
  for (const auto& id : robot_ids()) w << ' ' << id;
  return journal::world_identity(w.str());
}

TimeScale Profile::time_scale() const {
  return TimeScale{sim.clock.mode == sim::ClockMode::kLockstep, sim.clock.speed};
}

std::string config_dir() {
  if (const char* env = std::getenv("USAR_CONFIG_DIR"); env != nullptr && *env != '\0') return env;
  return USAR_SOURCE_CONFIG_DIR;
}

std::string resolve_profile_path(const std::string& name_or_path) {
  if (name_or_path.find('/') != std::string::npos ||
      (name_or_path.size() > 5 && name_or_path.substr(name_or_path.size() - 5) == ".yaml"))
    return name_or_path;
  return config_dir() + "/" + name_or_path + ".yaml";
}

namespace {

void read_qos_role(MapReader& m, QosRole& r) {
  m.get_enum<Reliability>("reliability", r.reliability,
                          {{"reliable", Reliability::kReliable}, {"best_effort", Reliability::kBestEffort}});
  m.get_enum<Durability>("durability", r.durability,
                         {{"volatile", Durability::kVolatile}, {"transient_local", Durability::kTransientLocal}});
  m.get("history", r.history_depth, IntRange{1, 100000});
  m.get("deadline_s", r.deadline_s, Range{0.0, 3600.0, "s"});
  m.get_enum<Liveliness>("liveliness", r.liveliness,
                         {{"automatic", Liveliness::kAutomatic}, {"manual_by_topic", Liveliness::kManualByTopic}});
  m.get("lease_s", r.lease_s, Range{0.0, 3600.0, "s"});
  m.get("max_instances", r.max_instances, IntRange{0, 100000000});
  m.get("heartbeat_piggyback", r.heartbeat_piggyback);
}

void read_qos(MapReader& m, QosRoles& q) {
  for (Role r : {Role::kSensor, Role::kCommand, Role::kOperator, Role::kReply, Role::kState, Role::kMap, Role::kAlert,
                 Role::kConfig, Role::kClock, Role::kRosOut, Role::kRosIn}) {
    if (auto sub = m.map(role_name(r))) read_qos_role(*sub, q.get(r));
  }
}

/// The highest domain the security governance names (system/security/usar-security).
constexpr int kSecureDomainMax = 230;

void read_dds(MapReader& m, DdsConfig& d, const std::string& dir) {
  m.get("domain", d.domain, IntRange{0, rtps::kMaxDomain});
  m.get_enum<Transport>("transport", d.transport,
                        {{"udp", Transport::kUdp}, {"shm", Transport::kShm}, {"udp+shm", Transport::kUdpShm}});
  m.get("interfaces", d.interfaces);
  m.get("socket_buffer_bytes", d.socket_buffer_bytes, IntRange{0, 1 << 30});
  if (auto hb = m.map("heartbeat")) hb->get("period_s", d.heartbeat.period_s, Range{0.001, 3600.0, "s"});
  if (auto disc = m.map("discovery")) {
    disc->get_enum<DiscoveryMode>("mode", d.discovery.mode,
                                  {{"multicast", DiscoveryMode::kMulticast}, {"server", DiscoveryMode::kServer}});
    disc->get("servers", d.discovery.servers);
    disc->get("initial_peers", d.discovery.initial_peers);
    disc->get("lease_s", d.discovery.lease_s, Range{0.5, 3600.0, "s"});
    disc->get("announce_s", d.discovery.announce_s, Range{0.1, 3600.0, "s"});
    if (d.discovery.announce_s >= d.discovery.lease_s)
      disc->error("announce_s", "must be shorter than lease_s (" + format_number(d.discovery.lease_s) +
                                    " s), or peers are dropped between announcements");
    if (d.discovery.mode == DiscoveryMode::kServer && d.discovery.servers.empty())
      disc->error("servers", "mode 'server' needs at least one Discovery Server, e.g. [\"127.0.0.1:11811\"]");
  }
  if (auto sec = m.map("security")) {
    const std::string before = d.security.dir;
    sec->get("dir", d.security.dir);
    if (d.security.dir != before && !d.security.dir.empty()) {
      // Relative to the profile file that names it (config/secure.yaml: ../security).
      std::filesystem::path p(d.security.dir);
      if (p.is_relative() && !dir.empty()) d.security.dir = (std::filesystem::path(dir) / p).lexically_normal().string();
    }
    sec->get("identity", d.security.identity);
    sec->get("handshake_timeout_s", d.security.handshake_timeout_s, Range{0.0, 3600.0, "s"});
    sec->get("handshake_ignore", d.security.handshake_ignore);
    sec->get("handshake_report", d.security.handshake_report);
    if (!d.security.identity.empty() &&
        d.security.identity.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.-") !=
            std::string::npos)
      sec->error("identity", "'" + d.security.identity +
                                 "' is not an identity name (allowed: letters, digits, '_', '.', '-'; a folder of "
                                 "dir/identities)");
  }
  if (d.security.enabled() && d.transport != Transport::kUdp)
    m.error("transport", std::string("'") + (d.transport == Transport::kShm ? "shm" : "udp+shm") +
                             "' with dds.security.dir set: the secure profile is tested over UDP only (allowed: udp; "
                             "docs/security.md)");
}

void read_ros2(MapReader& m, Ros2Config& r) {
  m.get("enabled", r.enabled);
  m.get("map_frame", r.map_frame);
}

void read_launch(MapReader& m, LaunchConfig& l) {
  m.get("sim", l.sim);
  m.get("controllers", l.controllers);
  m.get("intervention", l.intervention);
  m.get("bridge", l.bridge);
  m.get("stop_grace_s", l.stop_grace_s, Range{0.1, 120.0, "s"});
  m.get("run_dir", l.run_dir);
  m.get("status_period_s", l.status_period_s, Range{0.0, 3600.0, "s"});
  if (auto r = m.map("restart")) {
    r->get("enabled", l.restart.enabled);
    r->get("initial_backoff_s", l.restart.initial_backoff_s, Range{0.0, 600.0, "s"});
    r->get("backoff_factor", l.restart.backoff_factor, Range{1.0, 10.0});
    r->get("max_backoff_s", l.restart.max_backoff_s, Range{0.0, 3600.0, "s"});
    r->get("max_restarts", l.restart.max_restarts, IntRange{0, 1000});
    r->get("window_s", l.restart.window_s, Range{1.0, 86400.0, "s"});
    r->get("handshake_timeout_s", l.restart.handshake_timeout_s, Range{0.0, 3600.0, "s"});
    r->get("max_handshake_restarts", l.restart.max_handshake_restarts, IntRange{0, 1000});
    if (l.restart.max_backoff_s < l.restart.initial_backoff_s)
      r->error("max_backoff_s", "must be at least initial_backoff_s (" + format_number(l.restart.initial_backoff_s) +
                                    " s), or the first wait is already past the cap");
  }
}

void apply_layer(Profile& p, const YAML::Node& node, const std::string& file, Errors& errors) {
  MapReader root(node, file, "", errors);
  root.has("extends");  // a name or a list of names, resolved by the chain loader
  root.get("description", p.description);
  const std::string dir = std::filesystem::path(file).parent_path().string();
  if (auto m = root.map("dds")) read_dds(*m, p.dds, dir);
  if (auto m = root.map("qos")) read_qos(*m, p.qos);
  if (auto m = root.map("world")) sim::read_world_config(*m, p.world, dir);
  if (auto m = root.map("sim")) sim::read_sim_config(*m, p.sim);
  if (auto m = root.map("controller")) controller::read_controller_config(*m, p.controller);
  if (auto m = root.map("intervention")) intervention::read_intervention_config(*m, p.intervention);
  if (auto m = root.map("hmi")) bridge::read_bridge_config(*m, p.hmi);
  if (auto m = root.map("ros2")) read_ros2(*m, p.ros2);
  if (auto m = root.map("launch")) read_launch(*m, p.launch);
}

std::string base_profile_path(const std::string& file, const YAML::Node& e) {
  if (!e.IsScalar() || e.Scalar().empty())
    throw ConfigError(file + ":" + std::to_string(e.Mark().line + 1) +
                      ": extends: expected the name of a base profile or a list of them, e.g. 'extends: base' or "
                      "'extends: [lockstep, thesis]'");
  const std::string base = e.Scalar();
  std::string base_path = base;
  if (base_path.size() <= 5 || base_path.substr(base_path.size() - 5) != ".yaml") base_path += ".yaml";
  if (!std::filesystem::path(base_path).is_absolute())
    base_path = (std::filesystem::path(file).parent_path() / base_path).string();
  std::error_code ec;
  const bool found = std::filesystem::exists(base_path, ec);
  if (ec)  // e.g. a name too long for the file system: refused, never thrown past the loader
    throw ConfigError(file + ":" + std::to_string(e.Mark().line + 1) + ": extends: base profile '" + base +
                      "' cannot be looked up (" + ec.message() + ")");
  if (!found)
    throw ConfigError(file + ":" + std::to_string(e.Mark().line + 1) + ": extends: base profile '" + base +
                      "' not found (looked for " + base_path + ")");
  return base_path;
}

// The path that identifies a profile file (symbolic links and ".." resolved); the
// file exists (base_profile_path checked it), so failing here is a file-system error.
std::filesystem::path canonical_profile(const std::string& file) {
  std::error_code ec;
  auto c = std::filesystem::weakly_canonical(file, ec);
  if (ec) throw ConfigError(file + ": cannot resolve the profile's path (" + ec.message() + ")");
  return c;
}

// Applies `file` after its bases. `extends` names one base or a list, applied
// in order; a file already applied through an earlier base is not applied
// again (so `extends: [lockstep, thesis]`, both extending base, applies base,
// lockstep, thesis, then the file: base's values do not undo lockstep's).
void load_chain(Profile& p, const std::string& file, std::vector<std::string>& stack, Errors& errors) {
  const auto me = canonical_profile(file);
  for (const auto& f : stack)
    if (canonical_profile(f) == me)
      throw ConfigError(file + ": 'extends' forms a cycle (" + f + " is already being loaded)");
  for (const auto& f : p.files)
    if (canonical_profile(f) == me) return;
  YAML::Node node = config::load_file(file);
  if (node.IsMap() && node["extends"]) {
    const YAML::Node e = node["extends"];
    std::vector<std::string> bases;
    if (e.IsSequence()) {
      if (e.size() == 0)
        throw ConfigError(file + ":" + std::to_string(e.Mark().line + 1) + ": extends: the list of base profiles is empty");
      for (const auto& b : e) bases.push_back(base_profile_path(file, b));
    } else {
      bases.push_back(base_profile_path(file, e));
    }
    stack.push_back(file);
    for (const auto& b : bases) load_chain(p, b, stack, errors);
    stack.pop_back();
  }
  apply_layer(p, node, file, errors);
  p.files.push_back(file);
}

// "a.b.c=value" -> {a: {b: {c: value}}}
YAML::Node override_node(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("override '" + spec + "': expected dotted.key=value, e.g. sim.clock.mode=lockstep");
  const std::string key = spec.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(spec.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ConfigError("override '" + spec + "': the value is not valid YAML: " + e.what());
  }
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw ConfigError("override '" + spec + "': empty key segment");
    parts.push_back(part);
  }
  YAML::Node node = value;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    YAML::Node parent(YAML::NodeType::Map);
    parent[*it] = node;
    node = parent;
  }
  return node;
}

// Deep-merges mapping `from` into `into` (later values win).
void merge_into(YAML::Node into, const YAML::Node& from) {
  for (auto it = from.begin(); it != from.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (it->second.IsMap() && into[key] && into[key].IsMap()) {
      merge_into(into[key], it->second);
    } else {
      into[key] = it->second;
    }
  }
}

}  // namespace

Profile load_profile(const std::string& name_or_path, const std::vector<std::string>& overrides) {
  const std::string path = resolve_profile_path(name_or_path);
  std::error_code lookup;
  if (!std::filesystem::exists(path, lookup)) {
    std::string known;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(config_dir(), ec))
      if (e.path().extension() == ".yaml") known += (known.empty() ? "" : ", ") + e.path().stem().string();
    throw ConfigError("profile '" + name_or_path + "' not found (looked for " + path +
                      (lookup ? ": " + lookup.message() : std::string()) + "); profiles in " + config_dir() + ": " +
                      (known.empty() ? "none" : known));
  }
  Profile p;
  p.name = std::filesystem::path(path).stem().string();
  p.intervention.recognisers = intervention::default_recognisers();
  Errors errors;
  std::vector<std::string> stack;
  load_chain(p, path, stack, errors);
  // All overrides form one layer, so settings that belong together (a mode and
  // its parameters) can be given as separate --set arguments.
  if (!overrides.empty()) {
    YAML::Node merged(YAML::NodeType::Map);
    std::string names;
    for (const auto& o : overrides) {
      merge_into(merged, override_node(o));
      names += (names.empty() ? "'" : ", '") + o + "'";
    }
    apply_layer(p, merged, "override " + names, errors);
  }
  if (const char* env = std::getenv("USAR_DOMAIN"); env != nullptr && *env != '\0') {
    if (const auto d = rtps::parse_domain(env))
      p.dds.domain = *d;
    else
      errors.add({"environment", 0, 0, "USAR_DOMAIN", std::string("'") + env + "' is not a DDS domain (allowed: 0 .. " +
                                                        std::to_string(rtps::kMaxDomain) + ")"});
  }
  if (p.dds.security.enabled() && p.dds.domain > kSecureDomainMax)
    errors.add({"profile", 0, 0, "dds.domain",
                std::to_string(p.dds.domain) + " with dds.security.dir set: the governance covers domains 0 .. " +
                    std::to_string(kSecureDomainMax) + " (Cyclone DDS refuses higher ids; docs/security.md)"});
  errors.throw_if_any("invalid profile '" + p.name + "'");
  return p;
}

std::string summary(const Profile& p) {
  std::ostringstream o;
  o << "profile '" << p.name << "'";
  if (!p.description.empty()) o << " (" << p.description << ")";
  o << ": " << p.world.generator.robots << " robots; world ";
  if (p.world.source == sim::WorldSource::kFile)
    o << "from " << p.world.file;
  else
    o << "generated (seed " << p.world.generator.seed << ", " << format_number(p.world.generator.obstacle_coverage * 100)
      << " % obstacles, " << format_number(p.world.generator.width_m) << " x " << format_number(p.world.generator.height_m)
      << " m)";
  o << "; clock " << (p.sim.clock.mode == sim::ClockMode::kLockstep ? "lockstep" : "real time x" + format_number(p.sim.clock.speed));
  o << "; DDS domain " << p.dds.domain << " over "
    << (p.dds.transport == Transport::kUdp ? "UDP" : p.dds.transport == Transport::kShm ? "shared memory" : "UDP + shared memory")
    << (p.dds.discovery.mode == DiscoveryMode::kServer ? " with a Discovery Server" : " with multicast discovery");
  return o.str();
}

}  // namespace usar
