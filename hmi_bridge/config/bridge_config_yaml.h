#pragma once

#include "common/config/yaml_reader.h"
#include "hmi_bridge/core/bridge_config.h"

namespace usar::bridge {

/// Reads the profile's `hmi:` section.
void read_bridge_config(config::MapReader& m, BridgeConfig& c);

}  // namespace usar::bridge
