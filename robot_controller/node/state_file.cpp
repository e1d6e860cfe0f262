#include "robot_controller/node/state_file.h"

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "common/core/log.h"
#include "common/journal/journal.h"
#include "robot_controller/config/operator_state_yaml.h"

namespace usar::controller {

StateFiles::StateFiles(const ControllerConfig& cfg, HostedRobots& robots, std::function<void()> on_settled)
    : dir_(cfg.state_dir) {
  if (dir_.empty()) {
    log::warn("controller") << "controller.state_dir is empty: a restarted controller starts from the profile";
    return;
  }
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  // Reports come from the writer thread; log lines are whole lines, safe from any thread.
  writer_ = std::make_unique<journal::BackgroundReplacer>(
      "the operator state file", [](const std::string& file, const std::string& error) {
        const std::string robot = std::filesystem::path(file).stem().string();
        if (error.empty())
          log::info("controller") << robot << ": the operator state file is written again (" << file << ")";
        else
          log::warn("controller") << robot << ": " << error << " (a restarted controller would lose the operator's settings)";
      },
      journal::BackgroundReplacer::WriteFn{}, std::move(on_settled));
  for (auto& r : robots) {
    if (cfg.restore_state) restore(*r);
    write(*r);
  }
  flush();  // the files describe this run before the first tick
}

void StateFiles::flush() {
  if (writer_) writer_->flush();
}

std::uint64_t StateFiles::settled_revision(const std::string& robot_id) const {
  return writer_ ? writer_->settled_version(path(robot_id)) : std::numeric_limits<std::uint64_t>::max();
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
  // The journal's atomic replace on the writer thread (own temporary file, fsync, rename, fsync
  // of the folder): after kill -9 or a power cut the file is the old state or the new, whole.
  const std::uint64_t revision = r.core->operator_revision();
  writer_->submit(path(r.id), operator_state_to_yaml(r.id, r.core->operator_state()), revision);
  saved_[r.id] = revision;
}

void StateFiles::save_changed(HostedRobots& robots) {
  if (dir_.empty()) return;
  for (auto& r : robots) save_changed(*r);
}

void StateFiles::save_changed(HostedRobot& r) {
  if (dir_.empty()) return;
  if (auto it = saved_.find(r.id);
      it == saved_.end() || it->second != r.core->operator_revision() || writer_->failing(path(r.id)))
    write(r);  // changed, or its last write failed: (again) to the writer
}

}  // namespace usar::controller
