#include "launcher/mission.h"

#include <set>

namespace usar::launch {

std::vector<std::string> begin_mission(const Profile& profile, journal::MissionStart how) {
  std::set<std::string> folders;
  if (profile.launch.intervention && !profile.intervention.journal_path.empty())
    folders.insert(journal::journal_folder(profile.intervention.journal_path));
  if (profile.launch.bridge && !profile.hmi.journal_path.empty())
    folders.insert(journal::journal_folder(profile.hmi.journal_path));
  const std::string world = profile.world_identity();
  std::vector<std::string> out;
  for (const std::string& folder : folders) {
    const auto last = journal::read_mission(folder);
    const journal::Mission m = journal::open_mission(folder, world, how);
    out.push_back("mission " + m.id + (last && last->id == m.id ? " (continued)" : " (new)") + " in " + folder);
  }
  return out;
}

}  // namespace usar::launch
