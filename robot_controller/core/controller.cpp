#include "robot_controller/core/controller.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "common/core/rng.h"
#include "robot_controller/core/schema_types.h"

namespace usar::controller {

const char* behaviour_action_name(BehaviourAction a) {
  switch (a) {
    case BehaviourAction::kSwitch: return "BEHAVIOUR_SWITCH";
    case BehaviourAction::kAdd: return "BEHAVIOUR_ADD";
    case BehaviourAction::kRemove: return "BEHAVIOUR_REMOVE";
    case BehaviourAction::kAddSchema: return "BEHAVIOUR_ADD_SCHEMA";
    case BehaviourAction::kRemoveSchema: return "BEHAVIOUR_REMOVE_SCHEMA";
    case BehaviourAction::kSetParam: return "BEHAVIOUR_SET_PARAM";
    case BehaviourAction::kSave: return "BEHAVIOUR_SAVE";
    case BehaviourAction::kLoad: return "BEHAVIOUR_LOAD";
  }
  return "?";
}

namespace {

// The built-in behaviours, replaced or extended by name by the profile's.
std::vector<BehaviourConfig> merged_behaviours(const std::vector<BehaviourConfig>& configured) {
  std::vector<BehaviourConfig> out = builtin_behaviours();
  for (const auto& b : configured) {
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& x) { return x.name == b.name; });
    if (it != out.end())
      *it = b;
    else
      out.push_back(b);
  }
  return out;
}

}  // namespace

RobotController::RobotController(std::string robot_id, const ControllerConfig& cfg)
    : robot_id_(std::move(robot_id)),
      cfg_(cfg),
      obstacles_(2048),
      victims_(cfg.perception),
      landmarks_(cfg.perception),
      fsm_(cfg.fsm),
      joystick_(cfg.teleop),
      waypoints_(cfg.teleop),
      mediator_(cfg.mediator, cfg.drive),
      explorer_(cfg.explore),
      mode_(cfg.mediator.mode),
      weight_(cfg.mediator.autonomy_weight),
      override_(cfg.mediator.override_on) {
  behaviours_ = std::make_unique<BehaviourSet>(merged_behaviours(cfg.behaviours), cfg.active_behaviour,
                                               derive_seed(cfg.seed, robot_id_.c_str()),
                                               std::vector<std::string>{cfg.fsm.approach_behaviour});
  out_.schemas.resize(kMaxSchemasPerBehaviour);
  for (auto& s : out_.schemas) {
    s.name.reserve(64);
    s.type.reserve(32);
  }
  out_.notes.reserve(Mediator::kMaxNotes);
  near_.reserve(2048);
  out_.stop_reason.reserve(256);
  out_.behaviour.reserve(64);
  estop_reason_.reserve(256);
  if (cfg_.map.width_m > 0.0 && cfg_.map.height_m > 0.0) {
    explicit_extent_ = true;
    create_maps(GridGeometry::covering(cfg_.map.origin_x_m, cfg_.map.origin_y_m, cfg_.map.origin_x_m + cfg_.map.width_m,
                                       cfg_.map.origin_y_m + cfg_.map.height_m, cfg_.map.resolution_m));
  }
}

void RobotController::create_maps(const GridGeometry& g) {
  OccupancyRule rule;
  rule.hit_increment = cfg_.map.hit_increment;
  rule.persist_threshold = cfg_.map.black_threshold;
  map_ = std::make_unique<OccupancyGrid>(g, rule);
  const double x1 = g.origin_x + g.width * g.resolution, y1 = g.origin_y + g.height * g.resolution;
  search_ = std::make_unique<SearchMap>(GridGeometry::covering(g.origin_x, g.origin_y, x1, y1, cfg_.explore.search_cell_m));
  explorer_.drop();
  marked_ = false;
}

void RobotController::set_arena(double width_m, double height_m) {
  if (explicit_extent_) return;
  if (!(std::isfinite(width_m) && std::isfinite(height_m) && width_m > 0 && height_m > 0)) return;
  if (map_ && width_m == arena_w_ && height_m == arena_h_) return;
  arena_w_ = width_m;
  arena_h_ = height_m;
  const double m = cfg_.map.margin_m;
  create_maps(GridGeometry::covering(-m, -m, width_m + m, height_m + m, cfg_.map.resolution_m));
}

std::optional<std::pair<Vec2, Vec2>> RobotController::arena_bounds() const {
  if (explicit_extent_)
    return std::make_pair(Vec2(cfg_.map.origin_x_m, cfg_.map.origin_y_m),
                          Vec2(cfg_.map.origin_x_m + cfg_.map.width_m, cfg_.map.origin_y_m + cfg_.map.height_m));
  if (arena_w_ > 0.0) return std::make_pair(Vec2(0.0, 0.0), Vec2(arena_w_, arena_h_));
  return std::nullopt;
}

void RobotController::stop(const char* why) {
  out_.command = {};
  out_.blended = {};
  out_.autonomy = {};
  out_.joystick = {};
  out_.waypoint = {};
  out_.reverse = false;
  out_.schema_count = 0;
  out_.notes.clear();
  out_.goal = {};
  out_.stop_reason.assign(why);
}

const TickOutput& RobotController::tick(const Perception& p) {
  out_.tick = p.tick;
  out_.stamp = p.stamp;
  out_.pose = p.pose;
  out_.stop_reason.clear();
  const ModePolicy& policy = mode_policy(mode_);
  out_.fsm_suspended = !policy.runs_fsm;
  if (!is_finite(p.pose)) {
    stop("invalid odometry: the pose is not a finite number; stopped");
    return out_;
  }
  const SimTime now = p.stamp;
  const Pose2D& pose = p.pose;

  // Perceptual schemas and the map.
  obstacles_.update(p.laser);
  out_.invalid_beams = obstacles_.invalid_beams();
  if (p.laser.ranges.empty() || 2 * obstacles_.invalid_beams() > static_cast<int>(p.laser.ranges.size())) {
    char why[160];
    std::snprintf(why, sizeof why, "laser unusable: %d of %zu beams invalid (NaN, negative or below range_min); stopped",
                  obstacles_.invalid_beams(), p.laser.ranges.size());
    stop(why);
    return out_;
  }
  if (map_) {
    map_->begin_cycle(p.tick);
    const double c = std::cos(pose.theta), s = std::sin(pose.theta);
    for (const ObstacleReturn& r : obstacles_.returns())
      map_->hit({pose.x + c * r.x() - s * r.y(), pose.y + s * r.x() + c * r.y()});
  }
  // The searched map changes only when the view does: re-mark after the robot
  // moved 0.4 of a search cell or turned 2 deg (every cycle when turning fast).
  if (search_ && (!marked_ || (pose.position() - marked_pose_.position()).norm() > 0.4 * cfg_.explore.search_cell_m ||
                  std::abs(wrap_angle(pose.theta - marked_pose_.theta)) > deg_to_rad(2.0))) {
    search_->mark_view(pose, p.laser, obstacles_, 0.5 * deg_to_rad(cfg_.perception.camera_fov_deg),
                       cfg_.explore.search_range_m);
    marked_pose_ = pose;
    marked_ = true;
  }
  victims_.update(pose, p.blobs, now);
  landmarks_.update(p.fiducials, now);
  if (waypoints_.update(pose.position()) > 0) ++operator_revision_;

  // The FSM picks the behaviour; goal selection picks move-to-goal's point.
  if (policy.runs_fsm) {
    fsm_.step(victims_, pose, now);
  } else {
    fsm_.reset();
  }
  running_ = nullptr;
  if (fsm_.state() == FsmState::kApproach) running_ = behaviours_->find(cfg_.fsm.approach_behaviour);
  if (running_ == nullptr) running_ = &behaviours_->active();
  out_.fsm_state = fsm_.state();
  out_.behaviour.assign(running_->name());
  out_.goal = select_goal(fsm_, victims_, waypoints_, policy.waypoints_guide_autonomy, explorer_, search_.get(),
                          cfg_.explore.frontiers, pose, now);

  // The autonomy: the running behaviour's schemas.
  SchemaContext ctx{p, obstacles_, std::nullopt};
  if (out_.goal.kind != GoalKind::kNone) ctx.goal = out_.goal.point;
  const ActionVector autonomy = running_->evaluate(ctx, out_.schemas);
  out_.schema_count = running_->size();

  // The mediator: evaluate every source, blend by mode, drive.
  MediatorInputs in;
  in.mode = mode_;
  in.autonomy_weight = weight_;
  in.override_on = override_;
  in.emergency_stop = estop_;
  in.autonomy = autonomy;
  in.joystick = joystick_.vector(now);
  in.joystick_active = joystick_.active(now);
  in.joystick_reverse = joystick_.reverse(now);
  in.waypoint = waypoints_.vector(pose);
  in.waypoint_active = !waypoints_.empty();
  EvaluationScene scene;
  scene.pose = pose;
  scene.obstacles = &obstacles_;
  near_.clear();
  const double reach = mediator_.evaluator().reach();
  for (const ObstacleReturn& r : obstacles_.returns())
    if (r.range <= reach) near_.push_back(r);
  scene.near = &near_;
  scene.map = map_.get();
  if (const TrackedVictim* v = victims_.nearest_of_interest(pose, now, cfg_.fsm.seen_within_s))
    scene.object_of_interest = v->position;
  const MediatorOutput& mo = mediator_.step(in, scene);
  out_.autonomy = mo.autonomy;
  out_.joystick = mo.joystick;
  out_.waypoint = mo.waypoint;
  out_.blended = mo.blended;
  out_.reverse = mo.reverse;
  out_.command = mo.command;
  out_.notes = mo.notes;
  if (estop_) out_.stop_reason.assign(estop_reason_);
  return out_;
}

CommandResult RobotController::joystick(const JoystickInput& in, SimTime now) {
  CommandResult r = joystick_.set(in, now);
  if (!r.accepted) return r;
  touch(now);
  if (!mode_policy(mode_).executes_operator)
    r.detail = std::string("stored; mode ") + mode_name(mode_) + " does not execute joystick input";
  return r;
}

CommandResult RobotController::waypoints(const WaypointInput& in, SimTime now) {
  CommandResult r;
  switch (in.action) {
    case WaypointAction::kAdd: r = waypoints_.add(in.points, arena_bounds()); break;
    case WaypointAction::kClear:
      waypoints_.clear();
      r = CommandResult::ok();
      break;
    case WaypointAction::kSetGain: r = waypoints_.set_gain(in.gain); break;
  }
  if (!r.accepted) return r;
  touch(now);
  ++operator_revision_;
  const ModePolicy& policy = mode_policy(mode_);
  if (in.action == WaypointAction::kAdd && !policy.executes_operator && !policy.waypoints_guide_autonomy)
    r.detail = std::string("queued; mode ") + mode_name(mode_) + " neither executes waypoints nor steers towards them";
  return r;
}

CommandResult RobotController::behaviour(const BehaviourInput& in, SimTime now) {
  using A = BehaviourAction;
  if (in.action == A::kSave) {
    touch(now);
    return CommandResult::ok();
  }
  if (!mode_policy(mode_).accepts_behaviour_edits)
    return CommandResult::refused(std::string(behaviour_action_name(in.action)) + " refused: mode " + mode_name(mode_) +
                                  " runs its behaviours unchanged; set mode weighted, behaviour_switching or "
                                  "behaviour_weighting to edit them");
  EditResult e;
  switch (in.action) {
    case A::kSwitch: e = behaviours_->switch_to(in.behaviour); break;
    case A::kAdd: {
      if (in.has_document) {
        if (in.behaviours.size() != 1) {
          e = EditResult::refused("BEHAVIOUR_ADD's document must define exactly one behaviour (it defines " +
                                  std::to_string(in.behaviours.size()) + ")");
          break;
        }
        BehaviourConfig b = in.behaviours.front();
        if (!in.behaviour.empty() && b.name != in.behaviour) b.name = in.behaviour;
        e = behaviours_->add_behaviour(b);
      } else {
        BehaviourConfig b;
        b.name = in.behaviour;
        e = behaviours_->add_behaviour(b);
      }
      break;
    }
    case A::kRemove: e = behaviours_->remove_behaviour(in.behaviour); break;
    case A::kAddSchema: e = behaviours_->add_schema(in.behaviour, in.schema, in.schema_type); break;
    case A::kRemoveSchema: e = behaviours_->remove_schema(in.behaviour, in.schema); break;
    case A::kSetParam: e = behaviours_->set_param(in.behaviour, in.schema, in.param, in.value); break;
    case A::kLoad:
      if (!in.has_document) {
        e = EditResult::refused("BEHAVIOUR_LOAD needs a document (a YAML behaviour set)");
        break;
      }
      e = behaviours_->replace(in.behaviours, in.active);
      break;
    case A::kSave: break;
  }
  if (!e.ok) return CommandResult::refused(e.reason);
  touch(now);
  ++operator_revision_;
  return CommandResult::ok();
}

CommandResult RobotController::mode(const ModeInput& in, SimTime now) {
  switch (in.action) {
    case ModeAction::kSetMode: {
      if (in.mode < 0 || in.mode > static_cast<int>(Mode::kBehaviourWeighting))
        return CommandResult::refused("mode " + std::to_string(in.mode) +
                                      " is not one of 0 autonomous, 1 teleoperated, 2 weighted, 3 behaviour_switching, "
                                      "4 behaviour_weighting");
      mode_ = static_cast<Mode>(in.mode);
      break;
    }
    case ModeAction::kSetWeight:
      if (!std::isfinite(in.autonomy_weight) || in.autonomy_weight < 0.0 || in.autonomy_weight > 1.0)
        return CommandResult::refused("autonomy weight = " + format_number(in.autonomy_weight) +
                                      " is out of range (allowed: 0 .. 1)");
      weight_ = in.autonomy_weight;
      break;
    case ModeAction::kSetOverride: override_ = in.override_on; break;
  }
  touch(now);
  ++operator_revision_;
  CommandResult r = CommandResult::ok();
  if (in.action == ModeAction::kSetWeight && mode_ != Mode::kWeighted)
    r.detail = std::string("stored; the weight is used in mode weighted (now ") + mode_name(mode_) + ")";
  return r;
}

CommandResult RobotController::emergency_stop(bool engage, const std::string& operator_id,
                                              const std::string& command_id, SimTime now) {
  touch(now);
  ++operator_revision_;
  if (engage) {
    estop_ = true;
    estop_reason_ = "emergency stop engaged by operator '" + operator_id + "' (command '" + command_id +
                    "'); release it to move again";
    return CommandResult::ok();
  }
  const bool was = estop_;
  estop_ = false;
  estop_reason_.clear();
  return CommandResult::ok(was ? "" : "the emergency stop was not engaged");
}

OperatorState RobotController::operator_state() const {
  OperatorState s;
  s.mode = mode_;
  s.autonomy_weight = weight_;
  s.override_on = override_;
  s.emergency_stopped = estop_;
  s.waypoint_gain = waypoints_.gain();
  for (std::size_t i = 0; i < waypoints_.size(); ++i) s.waypoints.push_back(waypoints_.at(i));
  s.active_behaviour = behaviours_->active_name();
  s.behaviours = behaviours_->configs();
  return s;
}

CommandResult RobotController::restore(const OperatorState& s, SimTime now) {
  const int mode = static_cast<int>(s.mode);
  if (mode < 0 || mode > static_cast<int>(Mode::kBehaviourWeighting))
    return CommandResult::refused("restored mode " + std::to_string(mode) + " is not a mediator mode (0 .. 4)");
  if (!std::isfinite(s.autonomy_weight) || s.autonomy_weight < 0.0 || s.autonomy_weight > 1.0)
    return CommandResult::refused("restored autonomy weight = " + format_number(s.autonomy_weight) +
                                  " is out of range (allowed: 0 .. 1)");
  // Checked on copies first, so that a refusal changes nothing.
  WaypointManager queue(cfg_.teleop);
  if (CommandResult r = queue.set_gain(s.waypoint_gain); !r.accepted) return r;
  if (!s.waypoints.empty())
    if (CommandResult r = queue.add(s.waypoints, arena_bounds()); !r.accepted) return r;
  const auto problems = BehaviourSet::check(s.behaviours, s.active_behaviour, {cfg_.fsm.approach_behaviour});
  if (!problems.empty()) return CommandResult::refused("restored behaviour set: " + problems.front());
  if (CommandResult r = waypoints_.set_gain(s.waypoint_gain); !r.accepted) return r;
  waypoints_.clear();
  if (!s.waypoints.empty()) waypoints_.add(s.waypoints, arena_bounds());
  if (EditResult e = behaviours_->replace(s.behaviours, s.active_behaviour); !e.ok)
    return CommandResult::refused("restored behaviour set: " + e.reason);  // check() above refuses the same
  running_ = nullptr;
  mode_ = s.mode;
  weight_ = s.autonomy_weight;
  override_ = s.override_on;
  estop_ = s.emergency_stopped;
  estop_reason_ = estop_ ? "emergency stop engaged before the controller restarted; release it to move again" : "";
  touch(now);
  ++operator_revision_;
  return CommandResult::ok();
}

}  // namespace usar::controller
