#include "robot_controller/node/state_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/core/log.h"
#include "common/journal/journal.h"
#include "robot_controller/config/operator_state_yaml.h"

namespace usar::controller {

StateFiles::StateFiles(const ControllerConfig& cfg, HostedRobots& robots) : dir_(cfg.state_dir) {
  if (dir_.empty()) {
    log::warn("controller") << "controller.state_dir is empty: a restarted controller starts from the profile";
    return;
  }
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  for (auto& r : robots) {
    if (cfg.restore_state) restore(*r);
    write(*r);
  }
}

std::string StateFiles::path(const std::string& robot_id) const {
  return dir_.empty() ? std::string() : (std::filesystem::path(dir_) / (robot_id + ".yaml")).string();
}

void StateFiles::restore(HostedRobot& r) {
  const std::string file = path(r.id);
  std::ifstream in(file);
  if (!in) {
    log::warn("controller") << r.id << ": no operator state in " << file << " to restore: starting from the profile";
    return;
  }
  std::stringstream text;
  text << in.rdbuf();
  const ParsedOperatorState parsed = parse_operator_state(text.str(), file);
  if (!parsed.ok) {
    log::warn("controller") << r.id << ": the operator state file is damaged, starting from the profile: "
                            << parsed.error;
    return;
  }
  if (parsed.robot_id != r.id) {
    log::warn("controller") << r.id << ": " << file << " is robot '" << parsed.robot_id
                            << "''s state, not this robot's: starting from the profile";
    return;
  }
  const CommandResult res = r.core->restore(parsed.state, r.last_stamp);
  if (!res.accepted) {
    log::warn("controller") << r.id << ": the operator state in " << file << " was refused (" << res.reason
                            << "): starting from the profile";
    return;
  }
  const OperatorState& s = parsed.state;
  log::info("controller") << r.id << ": restored the operator's state from " << file << ": mode "
                          << mode_name(s.mode) << ", autonomy weight " << format_number(s.autonomy_weight)
                          << ", override " << (s.override_on ? "on" : "off") << ", " << s.waypoints.size()
                          << " waypoint(s) (gain " << format_number(s.waypoint_gain) << "), behaviour "
                          << s.active_behaviour << " of " << s.behaviours.size()
                          << (s.emergency_stopped ? ", EMERGENCY STOP engaged" : "");
}

void StateFiles::write(HostedRobot& r) {
  const std::uint64_t revision = r.core->operator_revision();
  const std::string file = path(r.id);
  try {
    // The journal's atomic replace (own temporary file, fsync, rename, fsync of the
    // folder): after kill -9 or a power cut the file is the old state or the new, whole.
    journal::replace_atomically(file, operator_state_to_yaml(r.id, r.core->operator_state()), false,
                                "the operator state file");
  } catch (const std::runtime_error& e) {
    if (!failed_[r.id])
      log::warn("controller") << r.id << ": " << e.what() << " (a restarted controller would lose the operator's settings)";
    failed_[r.id] = true;
    return;
  }
  failed_[r.id] = false;
  saved_[r.id] = revision;
}

void StateFiles::save_changed(HostedRobots& robots) {
  if (dir_.empty()) return;
  for (auto& r : robots)
    if (auto it = saved_.find(r->id); it == saved_.end() || it->second != r->core->operator_revision()) write(*r);
}

}  // namespace usar::controller
