#pragma once

#include <string>
#include <vector>

#include "common/core/dds_config.h"
#include "hmi_bridge/core/bridge_config.h"
#include "intervention/core/intervention_config.h"
#include "launcher/core/restart_config.h"
#include "robot_controller/core/controller_config.h"
#include "sim_service/core/sim_config.h"

namespace usar {

/// ROS 2 interoperability: standard per-robot streams in ROS 2's exact DDS layout.
struct Ros2Config {
  bool enabled = false;          ///< rt/<robot>/scan, /odom, /cmd_vel, rt/tf, rt/map, rt/clock, rt/goal_pose
  std::string map_frame = "map";
};

/// How the launcher composes processes.
struct LaunchConfig {
  bool sim = true;
  bool controllers = true;
  bool intervention = true;
  bool bridge = true;
  double stop_grace_s = 5.0;     ///< SIGTERM, then SIGKILL after this long
  std::string run_dir = "run";   ///< journals and logs (relative to the working directory)
  double status_period_s = 2.0;  ///< live status lines; 0 = off
  launch::RestartConfig restart; ///< restarting a service that died (backoff, budget)
};

/// A whole system configuration: what `./usar launch PROFILE` runs. Built from
/// defaults, then every file of the `extends` chain (base first), then any
/// command-line overrides; validated once while loading.
struct Profile {
  std::string name;                ///< e.g. "default"
  std::string description;
  std::vector<std::string> files;  ///< the files applied, base first
  DdsConfig dds;
  QosRoles qos;
  sim::WorldConfig world;
  sim::SimConfig sim;
  controller::ControllerConfig controller;
  intervention::InterventionConfig intervention;
  bridge::BridgeConfig hmi;
  Ros2Config ros2;
  LaunchConfig launch;

  /// Robot ids in order: a world file's robots (world.source = file; reads the
  /// file, throws if it cannot), else robot_1 .. robot_N (N = world.generator.robots).
  std::vector<std::string> robot_ids() const;
  TimeScale time_scale() const;
  /// The world's identity for missions (common/journal/mission.h): a hash of
  /// the world file's contents, or of the generator's inputs and seed, with
  /// the robots. Two runs on the same world have the same identity.
  std::string world_identity() const;
};

/// Folder holding the profiles: $USAR_CONFIG_DIR, else the source tree's config/.
std::string config_dir();

/// "default" -> <config_dir>/default.yaml; a value containing '/' or ending in
/// .yaml is taken as a path.
std::string resolve_profile_path(const std::string& name_or_path);

/// Loads and validates a profile. `overrides` are "dotted.key=value" strings
/// (e.g. "sim.clock.mode=lockstep"), applied last. The environment variable
/// USAR_DOMAIN, if set, replaces dds.domain (tests use it for isolation).
/// Throws config::ConfigError listing every problem (file, line, key, value,
/// what is allowed).
Profile load_profile(const std::string& name_or_path, const std::vector<std::string>& overrides = {});

/// One paragraph describing what a profile runs (for `usar_config check` and logs).
std::string summary(const Profile& p);

}  // namespace usar
