#pragma once

#include <string>
#include <vector>

#include "common/lockstep/tick_digest.h"
#include "hmi_bridge/core/commands.h"
#include "trials/core/operator_model.h"

namespace usar::trials {

/// Lockstep debugging (sim.clock.lockstep_digest_dir): the simulated operator's view of decision
/// tick `tick`, one record per part it decides from (each robot's status, which robots are
/// online, the open alerts, the victims, the map's obstacles, the attended robot's camera), so
/// usar_lockstep_diff can name the input in which two runs first differ. No-op when `log` is off.
void digest_view(lockstep::DigestLog& log, Tick tick, const OperatorView& v, const std::string& attended);
/// The commands the operator decided at `tick` (their full content; the detail lists their kinds).
void digest_commands(lockstep::DigestLog& log, Tick tick, const std::vector<bridge::OperatorCommand>& commands);

}  // namespace usar::trials
