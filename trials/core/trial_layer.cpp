#include "trials/core/trial_layer.h"

#include <filesystem>

namespace usar::trials {

TrialLayer trial_layer(const TrialSpec& t, int domain, int operator_every_ticks, const std::string& security_dir) {
  TrialLayer l;
  l.domain = domain;
  l.world_file = std::filesystem::absolute(t.world_file).string();
  l.robots = t.robots;
  l.laser_noise_sd_m = t.laser_noise_sd_m;
  l.seed = t.seed;
  l.system = t.system;
  l.operator_every_ticks = operator_every_ticks;
  if (!security_dir.empty()) l.security_dir = std::filesystem::absolute(security_dir).lexically_normal().string();
  return l;
}

const char* mediator_mode(ControlSystem s) {
  return s == ControlSystem::kAutonomous ? "autonomous" : s == ControlSystem::kTeleoperated ? "teleoperated" : "weighted";
}

}  // namespace usar::trials
