#pragma once

#include <string>

#include "system/profile/profile.h"

namespace usar::launch {

/// The docker-compose file for a profile: one service per process the
/// launcher would start (same programs, same arguments, built from
/// plan_processes()), plus an optional Fast DDS Discovery Server. The profile
/// is chosen at run time by the USAR_PROFILE environment variable; the robots
/// listed are those of `p`. Containers talk DDS over UDP on a bridge network.
std::string compose_file(const Profile& p, const std::string& profile_name);

}  // namespace usar::launch
