#include "common/journal/mission.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/journal/journal.h"

namespace usar::journal {

std::string world_identity(std::string_view canonical_world) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : canonical_world) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

Mission decide_mission(const std::optional<Mission>& last, const std::string& world, MissionStart how) {
  const bool same = last && last->world == world;
  if (how == MissionStart::kResume && !same)
    throw std::runtime_error(
        last ? "cannot resume mission " + last->id + ": it ran on another world (world " + last->world +
                   ", this run's is " + world + "); run with --new-mission to start a new one"
             : "there is no mission to resume (no mission.json); run without --resume to start one");
  if (same && how != MissionStart::kNew) return *last;
  Mission m;
  m.number = last ? last->number + 1 : 1;
  m.world = world;
  m.id = "m" + std::to_string(m.number) + "-" + world.substr(0, 8);
  return m;
}

std::string mission_file(const std::string& folder) { return (std::filesystem::path(folder) / "mission.json").string(); }

std::optional<Mission> read_mission(const std::string& folder) {
  std::ifstream f(mission_file(folder));
  if (!f) return std::nullopt;
  std::stringstream ss;
  ss << f.rdbuf();
  const Json j = Json::parse(ss.str(), nullptr, false);
  if (!j.is_object()) return std::nullopt;
  const auto id = j.find("id"), number = j.find("number"), world = j.find("world");
  if (id == j.end() || !id->is_string() || number == j.end() || !number->is_number_unsigned() || world == j.end() ||
      !world->is_string())
    return std::nullopt;
  return Mission{id->get<std::string>(), number->get<std::uint64_t>(), world->get<std::string>()};
}

Mission open_mission(const std::string& folder, const std::string& world, MissionStart how) {
  const std::optional<Mission> last = read_mission(folder);
  const Mission m = decide_mission(last, world, how);
  if (!last || last->id != m.id || last->world != m.world) {
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    const Json j = {{"id", m.id}, {"number", m.number}, {"world", m.world}};
    replace_atomically(mission_file(folder), j.dump() + "\n", false, "the mission file");
  }
  return m;
}

std::string journal_folder(const std::string& journal_path) {
  const std::filesystem::path p(journal_path);
  return p.has_parent_path() ? p.parent_path().string() : std::string(".");
}

}  // namespace usar::journal
