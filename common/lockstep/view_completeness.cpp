#include "common/lockstep/view_completeness.h"

#include <algorithm>
#include <utility>

namespace usar::lockstep {

ViewCompleteness::ViewCompleteness(std::vector<std::string> robots, int status_every, int candidates_every)
    : robots_(std::move(robots)),
      status_every_(status_every < 1 ? 1 : status_every),
      candidates_every_(candidates_every < 1 ? 1 : candidates_every) {}

void ViewCompleteness::set_robots(std::vector<std::string> robots) { robots_ = std::move(robots); }

void ViewCompleteness::on_status(const std::string& robot, Tick tick, std::uint32_t map_seq) {
  Robot& r = robot_[robot];
  r.has_status = true;
  r.status_tick = tick;
  r.map_needed = map_seq;
}

void ViewCompleteness::on_map(const std::string& robot, std::uint32_t seq) {
  Robot& r = robot_[robot];
  r.map_received = std::max(r.map_received, seq);
}

void ViewCompleteness::on_frame(const std::string& robot, Tick tick) {
  Robot& r = robot_[robot];
  r.has_frame = true;
  r.frame_tick = tick;
}

std::string ViewCompleteness::missing(Tick d, const std::string& attended) const {
  std::string why;
  check(d, attended, &why);
  return why;
}

bool ViewCompleteness::check(Tick d, const std::string& attended, std::string* why) const {
  bool ok = true;
  auto lack = [&](const std::string& what) {
    ok = false;
    if (why) *why += (why->empty() ? "" : ", ") + what;
    return why != nullptr;  // keep looking only to describe it all
  };
  const Tick status_tick = d - d % static_cast<Tick>(status_every_);
  for (const auto& id : robots_) {
    const auto it = robot_.find(id);
    if (it == robot_.end() || !it->second.has_status || it->second.status_tick < status_tick) {
      if (!lack(id + " status of tick " + std::to_string(status_tick))) return false;
    } else if (it->second.map_received < it->second.map_needed) {
      if (!lack(id + " map update " + std::to_string(it->second.map_needed))) return false;
    }
  }
  if (!attended.empty()) {
    const auto it = robot_.find(attended);
    if (it == robot_.end() || !it->second.has_frame || it->second.frame_tick < d)
      if (!lack(attended + " camera frame of tick " + std::to_string(d))) return false;
  }
  const Tick decided = d - d % static_cast<Tick>(candidates_every_);
  if (!registry_.complete_through(decided) && !lack("victim registry through tick " + std::to_string(decided)))
    return false;
  if (wait_alerts_ && !alerts_.complete_through(d) && !lack("alerts through tick " + std::to_string(d))) return false;
  return ok;
}

}  // namespace usar::lockstep
