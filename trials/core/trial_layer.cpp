#include "trials/core/trial_layer.h"

#include <filesystem>

namespace usar::trials {

TrialLayer trial_layer(const TrialSpec& t, int domain, int operator_every_ticks) {
  TrialLayer l;
  l.domain = domain;
  l.world_file = std::filesystem::absolute(t.world_file).string();
  l.robots = t.robots;
  l.laser_noise_sd_m = t.laser_noise_sd_m;
  l.seed = t.seed;
  l.system = t.system;
  l.operator_every_ticks = operator_every_ticks;
  return l;
}

const char* mediator_mode(ControlSystem s) {
  return s == ControlSystem::kAutonomous ? "autonomous" : s == ControlSystem::kTeleoperated ? "teleoperated" : "weighted";
}

}  // namespace usar::trials
