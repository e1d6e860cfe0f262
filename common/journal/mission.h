#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace usar::journal {

// Missions: the durable state of a run (journals) belongs to a mission, and a
// mission to one world. The folder of a journal holds `mission.json`, the
// mission its journals belong to: {"id":"m3-1a2b3c4d","number":3,"world":"<identity>"}.
// A service opening its journal uses the folder's mission if it is on the
// running world and starts a new one otherwise; a journal whose header names
// another mission is set aside (journal.h), never replayed.

/// A mission: its id ("m<number>-<first 8 hex digits of the world>"), its number in this folder, its world.
struct Mission {
  std::string id;
  std::uint64_t number = 0;
  std::string world;  ///< world identity (world_identity())
};

/// How a run treats the folder's last mission.
enum class MissionStart {
  kAuto,    ///< continue it if it is on the running world, else start a new one
  kNew,     ///< always start a new one (`--new-mission`)
  kResume,  ///< continue it; an error if there is none or it is on another world (`--resume`)
};

/// 16 hex digits: FNV-1a (64-bit) of `canonical_world`, the text that
/// describes a resolved world exactly (its file's contents or its generator
/// inputs, with the seed and the robots).
std::string world_identity(std::string_view canonical_world);

/// The mission a run on `world` uses, given the folder's `last` one. Pure.
/// Throws std::runtime_error for kResume without a matching last mission,
/// saying which mission there is and how to start a new one.
Mission decide_mission(const std::optional<Mission>& last, const std::string& world, MissionStart how);

/// `<folder>/mission.json`.
std::string mission_file(const std::string& folder);

/// The folder's mission, if it has a readable one (a damaged file counts as none).
std::optional<Mission> read_mission(const std::string& folder);

/// Decides (decide_mission) and records the mission in `<folder>/mission.json`
/// (atomically, only if it changed). Throws std::runtime_error.
Mission open_mission(const std::string& folder, const std::string& world, MissionStart how);

/// The folder a journal at `journal_path` keeps its mission file in ("." for a bare file name).
std::string journal_folder(const std::string& journal_path);

/// Drops from `items` (restored from a journal) those whose robot (`robot_of(item)`; "" keeps
/// it) is not one of `robots`, the running world's: nothing of another robot is ever
/// restored. Returns one line per robot dropped: "<n> <what> of <robot>, which is not in the
/// running world, not restored".
template <class T, class RobotOf>
std::vector<std::string> drop_foreign_robots(std::vector<T>& items, const std::vector<std::string>& robots,
                                             RobotOf robot_of, const std::string& what) {
  const std::set<std::string> running(robots.begin(), robots.end());
  std::map<std::string, int> dropped;
  std::vector<T> kept;
  for (T& x : items) {
    const std::string& robot = robot_of(x);
    if (robot.empty() || running.count(robot) != 0)
      kept.push_back(std::move(x));
    else
      ++dropped[robot];
  }
  items = std::move(kept);
  std::vector<std::string> out;
  for (const auto& [robot, n] : dropped)
    out.push_back(std::to_string(n) + " " + what + " of " + robot + ", which is not in the running world, not restored");
  return out;
}

}  // namespace usar::journal
