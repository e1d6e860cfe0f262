#pragma once

#include <string>

#include "launcher/core/restart_policy.h"
#include "system/profile/profile.h"

namespace usar::launch {

/// The docker-compose file for a profile: one service per process the
/// launcher would start (same programs, same arguments, built from
/// plan_processes()), plus an optional Fast DDS Discovery Server. The profile
/// is chosen at run time by the USAR_PROFILE environment variable; the robots
/// listed are those of `p`. Containers talk DDS over UDP on a bridge network.
std::string compose_file(const Profile& p, const std::string& profile_name);

/// A service's compose `restart:` policy from the profile's launch.restart: `on-failure:<max_restarts>`
/// (Docker's own backoff, doubling from 100 ms; Docker counts restarts in a row, not per window),
/// `"no"` for the sim (its death ends the mission) and when restarts are off or none are allowed.
std::string compose_restart(const std::string& program, const RestartConfig& r);

}  // namespace usar::launch
