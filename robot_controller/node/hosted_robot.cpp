#include "robot_controller/node/hosted_robot.h"

namespace usar::controller {

HostedRobot::HostedRobot(const std::string& robot_id, std::size_t index, std::size_t count,
                         const ControllerConfig& cfg)
    : id(robot_id), config(cfg), core(std::make_unique<RobotController>(robot_id, cfg)), schedule(cfg, index, count) {}

void HostedRobot::restart() {
  core = std::make_unique<RobotController>(id, config);
  if (arena_w > 0.0) core->set_arena(arena_w, arena_h);
  schedule.force_snapshot();
  published_revision = 0;
}

HostedRobots::HostedRobots(const std::vector<std::string>& ids, const ControllerConfig& cfg) {
  for (std::size_t i = 0; i < ids.size(); ++i) {
    robots_.push_back(std::make_unique<HostedRobot>(ids[i], i, ids.size(), cfg));
    by_id_[ids[i]] = robots_.back().get();
  }
}

HostedRobot* HostedRobots::find(const std::string& id) {
  auto it = by_id_.find(id);
  return it == by_id_.end() ? nullptr : it->second;
}

void HostedRobots::set_arena(double width, double height) {
  for (auto& r : robots_) {
    r->arena_w = width;
    r->arena_h = height;
    r->core->set_arena(width, height);
  }
}

}  // namespace usar::controller
