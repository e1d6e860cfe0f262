#include "sim_service/core/simulation.h"

#include <algorithm>
#include <cmath>

#include "common/core/params.h"
#include "sim_service/core/ray_caster.h"

namespace usar::sim {

Simulation::Simulation(World world, const SimConfig& cfg, bool occluded)
    : world_(std::move(world)),
      cfg_(cfg),
      physics_(static_boxes(world_), world_.robots, cfg.robot, cfg.contact),
      sensors_(world_, cfg_, occluded) {
  actuators_.resize(world_.robots.size());
  for (auto& a : actuators_) a.stop_reason = "no velocity command received yet";
  physics_.poses(poses_);
  previous_poses_ = poses_;
  for (std::size_t i = 0; i < world_.robots.size(); ++i) {
    const char* id = world_.robots[i].id.c_str();
    noise_.emplace_back(derive_seed(cfg.noise_seed, id));
    odometry_.emplace_back(poses_[i], cfg.odometry, derive_seed(cfg.noise_seed + 1, id));
  }
  sensors_.set_robots(poses_);
}

Simulation::~Simulation() = default;

std::size_t Simulation::robot_count() const { return world_.robots.size(); }
const std::string& Simulation::robot_id(std::size_t i) const { return world_.robots[i].id; }

int Simulation::index_of(const std::string& id) const {
  for (std::size_t i = 0; i < world_.robots.size(); ++i)
    if (world_.robots[i].id == id) return static_cast<int>(i);
  return -1;
}

SimTime Simulation::now() const {
  return SimTime{SimTime::from_seconds(cfg_.clock.tick_s).ns * static_cast<std::int64_t>(tick_)};
}

CommandResult Simulation::command(std::size_t i, Velocity v, Tick answered) {
  ActuatorState& a = actuators_[i];
  if (!std::isfinite(v.linear) || !std::isfinite(v.angular)) {
    ++a.refused;
    a.last_refusal = "refused command (linear " + format_number(v.linear) + " m/s, angular " +
                     format_number(v.angular) + " rad/s): not a finite number; the previous command stays in force";
    return {CommandVerdict::kRefused, a.last_refusal};
  }
  CommandResult result;
  const double vmax = cfg_.robot.max_linear, wmax = cfg_.robot.max_angular;
  if (std::abs(v.linear) > vmax || std::abs(v.angular) > wmax) {
    ++a.clamped;
    result.verdict = CommandVerdict::kClamped;
    result.reason = "clamped command (linear " + format_number(v.linear) + " m/s, angular " +
                    format_number(v.angular) + " rad/s) to the limits (" + format_number(vmax) + " m/s, " +
                    format_number(wmax) + " rad/s)";
    a.last_clamp = result.reason;
    v.linear = std::clamp(v.linear, -vmax, vmax);
    v.angular = std::clamp(v.angular, -wmax, wmax);
  }
  a.commanded = v;
  a.has_command = true;
  a.last_command_tick = answered;
  a.last_command_time = now();
  a.safe_stopped = false;
  a.stop_reason.clear();
  return result;
}

void Simulation::note_deadline_missed(std::size_t i) { ++actuators_[i].deadline_misses; }

void Simulation::step() {
  const double dt = cfg_.clock.tick_s;
  const SimTime t = now();
  const SimTime timeout = SimTime::from_seconds(cfg_.command_timeout_s);
  for (std::size_t i = 0; i < actuators_.size(); ++i) {
    ActuatorState& a = actuators_[i];
    Velocity target = a.commanded;
    if (!a.has_command) {
      target = {};
    } else if (t - a.last_command_time >= timeout) {
      if (!a.safe_stopped) {
        a.safe_stopped = true;
        a.stop_reason = "safe stop: no velocity command for " + format_number((t - a.last_command_time).seconds()) +
                        " s of sim time (timeout " + format_number(cfg_.command_timeout_s) + " s)";
      }
      target = {};
    }
    const double dv = cfg_.robot.max_linear_accel * dt, dw = cfg_.robot.max_angular_accel * dt;
    a.applied.linear = std::clamp(target.linear, a.applied.linear - dv, a.applied.linear + dv);
    a.applied.angular = std::clamp(target.angular, a.applied.angular - dw, a.applied.angular + dw);
    physics_.set_drive(i, a.applied.linear, a.applied.angular);
  }
  physics_.step(dt, cfg_.clock.physics_substeps);
  ++tick_;
  previous_poses_.swap(poses_);
  physics_.poses(poses_);
  for (std::size_t i = 0; i < odometry_.size(); ++i) odometry_[i].update(previous_poses_[i], poses_[i]);
  sensors_.set_robots(poses_);
}

void Simulation::perceive(std::size_t i, Perception& out) {
  out.tick = tick_;
  out.stamp = now();
  out.pose = odometry_[i].pose();
  out.linear = physics_.linear_velocity(i);
  out.angular = physics_.angular_velocity(i);
  sensors_.laser(i, out.laser, noise_[i]);
  sensors_.camera(i, out.blobs);
  sensors_.fiducials(i, out.fiducials);
}

TruthState Simulation::truth(std::size_t i) const {
  TruthState s;
  s.pose = poses_[i];
  s.speed = physics_.linear_velocity(i);
  s.in_contact = physics_.in_contact(i);
  const ActuatorState& a = actuators_[i];
  const bool commanded = std::abs(a.applied.linear) > 0.02;
  s.wedged = commanded && s.in_contact && std::abs(s.speed) < 0.01;
  s.safe_stopped = a.safe_stopped;
  s.commanded_linear = a.commanded.linear;
  return s;
}

}  // namespace usar::sim
