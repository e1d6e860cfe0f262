#pragma once

#include <cstdint>
#include <string>

#include "trials/core/study.h"

namespace usar::trials {

/// What one trial sets over its study's profile: written per trial as a YAML
/// profile layer (trial.yaml, `extends: <study profile>`) that every process of
/// the trial loads with --profile (trials/config/trials_yaml.h, write_trial_layer).
struct TrialLayer {
  int domain = 0;                  ///< the trial's DDS domain
  std::string world_file;          ///< absolute path of the trial's world file
  int robots = 3;                  ///< robots in the world, all hosted by one controller process
  double laser_noise_sd_m = 0.0;   ///< laser range noise, m
  std::uint32_t seed = 1;          ///< the sim's noise seed
  ControlSystem system = ControlSystem::kBlending;
  int operator_every_ticks = 5;    ///< the simulated operator's decision period, ticks (>= 1)
  /// DDS Security: the trials kit's folder (absolute; each process names its identity), or
  /// empty: security off (docs/trials.md, "Secure trials").
  std::string security_dir;
  /// Lockstep debugging (usar_trials --digest): the folder for the processes' per-tick digests
  /// (sim.clock.lockstep_digest_dir, absolute), or empty: off.
  std::string digest_dir;
};

/// The layer of trial `t` on DDS domain `domain`; `operator_every_ticks` is the
/// operator profile's decision period in sim ticks; `security_dir` the trials kit's folder, or
/// empty (plain). Makes the world file and the folder absolute.
TrialLayer trial_layer(const TrialSpec& t, int domain, int operator_every_ticks, const std::string& security_dir = {});

/// The controller's mediator mode that runs control system `s`:
/// "autonomous", "teleoperated" or "weighted" (blending).
const char* mediator_mode(ControlSystem s);

}  // namespace usar::trials
