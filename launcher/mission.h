#pragma once

#include <string>
#include <vector>

#include "common/journal/mission.h"
#include "system/profile/profile.h"

namespace usar::launch {

/// Decides the mission of a run before any service starts (`--new-mission`:
/// kNew, `--resume`: kResume, else kAuto) and records it in the folder of
/// every journal the profile's services keep (intervention.journal_path,
/// hmi.journal_path), where the services find it. Returns one line per
/// folder for the log ("mission m2-1a2b3c4d (new) in run"). Throws
/// std::runtime_error (e.g. --resume with no mission of this world).
std::vector<std::string> begin_mission(const Profile& profile, journal::MissionStart how);

}  // namespace usar::launch
