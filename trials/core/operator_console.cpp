#include "trials/core/operator_console.h"

#include <algorithm>
#include <utility>

namespace usar::trials {

OperatorConsole::OperatorConsole(std::optional<Lockstep> lockstep) : lockstep_(lockstep.has_value()) {
  if (lockstep)
    complete_ = std::make_unique<lockstep::ViewCompleteness>(std::vector<std::string>{}, lockstep->status_every_ticks,
                                                             lockstep->candidates_every_ticks);
}

void OperatorConsole::on_clock(SimTime now) { now_ = now; }

void OperatorConsole::on_world(double width_m, double height_m, std::vector<std::string> robot_ids) {
  width_ = width_m;
  height_ = height_m;
  robot_ids_ = std::move(robot_ids);
  have_world_ = true;
  if (complete_) complete_->set_robots(robot_ids_);
}

void OperatorConsole::on_status(RobotStatus s) {
  RobotView& r = robots_[s.robot_id];
  r.robot_id = s.robot_id;
  r.pose = s.pose;
  r.waypoints = std::move(s.waypoints);
  if (complete_) complete_->on_status(s.robot_id, s.tick, s.map_seq);
}

// In lockstep the fleet state's online flag is not part of the view: the bridge judges it by its
// own wall clock (a status older than kStatusTimeout), so under load a robot whose status the sim
// held back for 2 s of wall time showed offline at some decisions and not in another run (the
// operator then skipped it). A lockstep view has every robot's status of the tick (a robot whose
// controller is gone makes the view incomplete, counted), so every robot in it is online.
void OperatorConsole::on_fleet(const std::string& robot_id, bool online) {
  if (lockstep_) return;
  auto it = robots_.find(robot_id);
  if (it != robots_.end()) it->second.online = online;
}

void OperatorConsole::on_alert(std::uint64_t sequence, const AlertView& alert, bool resolved) {
  if (complete_) complete_->alerts().on_record(sequence);
  if (resolved) alerts_.erase(alert.id);
  else alerts_[alert.id] = alert;
}

void OperatorConsole::on_alert_gone(std::uint64_t sequence) {
  if (complete_) complete_->alerts().on_record(sequence);
}

void OperatorConsole::on_victim(std::uint64_t sequence, const RegistryRecord& r) {
  VictimView& v = victims_[r.victim_id];
  v.id = r.victim_id;
  v.position = r.position;
  v.label = r.label;
  if (complete_) complete_->registry().on_record(sequence);
}

void OperatorConsole::on_victim_gone(std::uint64_t sequence) {
  if (complete_) complete_->registry().on_record(sequence);
}

void OperatorConsole::on_registry_progress(const lockstep::Progress& p) {
  if (complete_) complete_->registry().on_progress(p);
}

void OperatorConsole::on_alert_progress(const lockstep::Progress& p) {
  if (complete_) complete_->alerts().on_progress(p);
}

void OperatorConsole::on_map(const std::string& source, std::uint32_t seq, bool full_snapshot, const GridGeometry& g,
                             Tick tick, const std::vector<std::uint32_t>& cells,
                             const std::vector<std::int8_t>& values) {
  if (full_snapshot && !lockstep_) map_ = std::make_unique<bridge::MergedMap>();
  if (map_->apply(g, tick, cells, values)) map_tick_ = std::max(map_tick_, tick);
  if (complete_) complete_->on_map(source, seq);
}

void OperatorConsole::on_frame(const std::string& robot_id, Tick tick, std::vector<Blob> blobs) {
  blobs_[robot_id] = std::move(blobs);
  if (complete_) complete_->on_frame(robot_id, tick);
}

void OperatorConsole::on_reply(const std::string& command_id, bool accepted) {
  if (accepted) ++accepted_;
  else ++rejected_;
  if (lockstep_) replied_.insert(command_id);
}

OperatorView OperatorConsole::view(double cell_m, const std::string& attended) const {
  OperatorView v;
  v.now = now_;
  v.arena_width = width_;
  v.arena_height = height_;
  for (const auto& id : robot_ids_) {
    auto it = robots_.find(id);
    if (it != robots_.end()) v.robots.push_back(it->second);
  }
  for (const auto& [id, a] : alerts_) v.open_alerts.push_back(a);
  for (const auto& [id, vv] : victims_) v.victims.push_back(vv);
  if (map_->geometry()) v.obstacles = bridge::shown_cell_centres(map_->display(map_tick_, cell_m));
  const auto b = blobs_.find(attended);
  if (b != blobs_.end()) v.attended_blobs = b->second;
  return v;
}

bool OperatorConsole::watch(const std::string& attended) {
  if (attended == watching_) return false;
  watching_ = attended;
  blobs_.clear();
  return true;
}

bool OperatorConsole::view_complete(Tick d, const std::string& attended) const {
  return complete_ && complete_->complete(d, attended);
}

std::string OperatorConsole::view_missing(Tick d, const std::string& attended) const {
  return complete_ ? complete_->missing(d, attended) : std::string("a lockstep console");
}

bool OperatorConsole::take_reply(const std::string& command_id) { return replied_.erase(command_id) > 0; }

}  // namespace usar::trials
