#include "robot_controller/core/controller.h"

#include <cmath>
#include <stdexcept>

#include "common/core/rng.h"
#include "robot_controller/core/drive.h"
#include "robot_controller/core/schema_types.h"

namespace usar::controller {

RobotController::RobotController(std::string robot_id, const ControllerConfig& cfg)
    : robot_id_(std::move(robot_id)), cfg_(cfg), active_(cfg.active_behaviour) {
  std::vector<BehaviourConfig> behaviours = cfg.behaviours;
  if (behaviours.empty()) behaviours.push_back(thesis_explore_behaviour());
  const BehaviourConfig* active = nullptr;
  for (const auto& b : behaviours)
    if (b.name == active_) active = &b;
  if (active == nullptr) throw std::invalid_argument("active behaviour '" + active_ + "' is not defined");
  const std::uint64_t seed = derive_seed(cfg.seed, robot_id_.c_str());
  for (const auto& s : active->schemas) {
    auto schema = make_schema(s.type, s.params, seed);
    if (!schema) throw std::invalid_argument("unknown schema type '" + s.type + "'");
    slots_.push_back({s, std::move(schema)});
  }
  out_.schemas.resize(slots_.size());
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    out_.schemas[i].name = slots_[i].config.name;
    out_.schemas[i].type = slots_[i].config.type;
  }
}

const TickOutput& RobotController::tick(const Perception& p) {
  out_.stop_reason.clear();
  if (!is_finite(p.pose)) {
    out_.command = {};
    out_.blended = {};
    out_.stop_reason = "invalid odometry (not a finite pose): stopped";
    return out_;
  }
  SchemaContext ctx{p, std::nullopt};
  ActionVector sum;
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const ActionVector v = slots_[i].schema->update(ctx).scaled(slots_[i].config.gain);
    out_.schemas[i].gain = slots_[i].config.gain;
    out_.schemas[i].vector = v;
    if (v.is_finite()) sum += v;
  }
  out_.autonomy = sum;
  out_.blended = sum;
  out_.command = to_velocity(sum, cfg_.drive);
  return out_;
}

}  // namespace usar::controller
