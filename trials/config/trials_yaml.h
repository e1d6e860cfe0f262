#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "trials/core/operator_model.h"
#include "trials/core/operator_stats.h"
#include "trials/core/study.h"
#include "trials/core/trial_layer.h"

namespace usar::trials {

/// Loads a simulated operator's profile (trials/config/operator.yaml): strict,
/// every key optional over OperatorProfile's defaults; throws
/// config::ConfigError naming the file, key, value and what is allowed.
OperatorProfile load_operator_profile(const std::string& file);

/// Loads a study (trials/config/thesis.yaml and friends), same rules.
StudyConfig load_study(const std::string& file);

/// "autonomous" | "teleoperated" | "blending".
ControlSystem parse_control_system(const std::string& name);

/// A trial's profile layer as YAML: `extends: <extends>` (a profile path or
/// name, as profile files give it) and the keys the trial sets over it.
std::string trial_layer_yaml(const TrialLayer& layer, const std::string& extends);

/// Writes trial_layer_yaml(layer, extends) to `file`; throws std::runtime_error if it cannot.
void write_trial_layer(const TrialLayer& layer, const std::string& extends, const std::string& file);

/// Writes the operator's counts to `file` (YAML); throws std::runtime_error if it cannot.
void write_operator_stats(const OperatorStats& stats, const std::string& file);

/// Reads a file write_operator_stats wrote: strict (unknown keys are errors),
/// throws config::ConfigError naming the file, key and value.
OperatorStats load_operator_stats(const std::string& file);

}  // namespace usar::trials
