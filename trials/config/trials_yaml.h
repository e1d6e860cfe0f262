#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "trials/core/operator_model.h"
#include "trials/core/study.h"

namespace usar::trials {

/// Loads a simulated operator's profile (trials/config/operator.yaml): strict,
/// every key optional over OperatorProfile's defaults; throws
/// config::ConfigError naming the file, key, value and what is allowed.
OperatorProfile load_operator_profile(const std::string& file);

/// Loads a study (trials/config/thesis.yaml and friends), same rules.
StudyConfig load_study(const std::string& file);

/// "autonomous" | "teleoperated" | "blending".
ControlSystem parse_control_system(const std::string& name);

}  // namespace usar::trials
