#pragma once

#include "common/config/yaml_reader.h"
#include "intervention/core/intervention_config.h"

namespace usar::intervention {

/// Reads the profile's `intervention:` section (memory_cycles, journal_path,
/// journal_sync, resolved_history, recognisers). `recognisers` is a mapping of
/// name -> {type, enabled, severity, raise_after_cycles, clear_after_cycles,
/// params}; a name already configured (by a base profile or the defaults) is
/// modified, a new name adds a recogniser (its type is then required).
void read_intervention_config(config::MapReader& m, InterventionConfig& c);

}  // namespace usar::intervention
