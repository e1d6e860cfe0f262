#pragma once

#include <cstdint>

#include "common/core/geometry.h"

namespace usar {

/// What a victim is known to be (thesis 4.5.1: green real, blue negative):
/// a robot's own classification, an operator's label, a registry record's.
enum class VictimLabel { kUnknown, kReal, kNegative };

/// A record of the fleet's victim registry (VictimRecord_, rt/usar/victim_registry)
/// as the programs that read it use it: the controllers, the intervention
/// service, the simulated operator and the trials' metrics. Converted from the
/// message once (common/dds/convert.h, with dds::decided_at for when the bridge
/// decided it); the HMI bridge writes the records.
struct RegistryRecord {
  std::uint32_t victim_id = 0;
  Vec2 position{0.0, 0.0};  ///< world frame, m
  VictimLabel label = VictimLabel::kUnknown;
};

}  // namespace usar
