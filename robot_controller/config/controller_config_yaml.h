#pragma once

#include "common/config/yaml_reader.h"
#include "robot_controller/core/controller_config.h"

namespace usar::controller {

/// Reads the profile's `controller:` section. Behaviours are a mapping of
/// behaviour name -> {schemas: {instance name -> {type, gain, params}}}; a
/// behaviour given again in a later profile replaces the earlier one, and a
/// profile's behaviour replaces the built-in one of the same name (explore, approach).
void read_controller_config(config::MapReader& m, ControllerConfig& c);

/// Reads the behaviours mapping (`behaviours:` of the profile or of a behaviour
/// set document) into `behaviours`, replacing same-named entries.
void read_behaviours(config::MapReader& m, std::vector<BehaviourConfig>& behaviours);

/// Parses a mode name ("autonomous", "teleoperated", "weighted",
/// "behaviour_switching", "behaviour_weighting").
const std::vector<std::pair<std::string, Mode>>& mode_names();

}  // namespace usar::controller
