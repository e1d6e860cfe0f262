#include "robot_controller/core/mediator/mediator.h"

#include <cmath>

#include "robot_controller/core/drive.h"

namespace usar::controller {

Mediator::Mediator(const MediatorConfig& cfg, const DriveConfig& drive)
    : cfg_(cfg), drive_(drive), evaluator_(cfg.evaluator, drive), drive_mapper_(drive) {
  out_.notes.reserve(kMaxNotes);
}

const MediatorOutput& Mediator::step(const MediatorInputs& in, const EvaluationScene& scene) {
  const ModePolicy& policy = mode_policy(in.mode);
  out_.notes.clear();
  out_.autonomy = in.autonomy.is_finite() ? in.autonomy : ActionVector{};
  out_.joystick = in.joystick.is_finite() ? in.joystick : ActionVector{};
  out_.waypoint = in.waypoint.is_finite() ? in.waypoint : ActionVector{};
  out_.reverse = false;
  if (in.emergency_stop) {
    out_.blended = {};
    out_.command = {};
    drive_mapper_.reset();
    return out_;
  }
  if (policy.executes_autonomy)
    out_.autonomy =
        evaluator_.evaluate(out_.autonomy, false, scene, false, CommandSource::kAutonomy, out_.notes).vector;
  const bool joystick = policy.executes_operator && in.joystick_active;
  const bool waypoint = policy.executes_operator && in.waypoint_active;
  if (joystick)
    out_.joystick = evaluator_
                        .evaluate(out_.joystick, in.joystick_reverse, scene, in.override_on, CommandSource::kJoystick,
                                  out_.notes)
                        .vector;
  if (waypoint)
    out_.waypoint =
        evaluator_.evaluate(out_.waypoint, false, scene, in.override_on, CommandSource::kWaypoints, out_.notes).vector;

  BlendInputs b;
  b.autonomy = out_.autonomy;
  if (joystick) b.operator_vector += out_.joystick;
  if (waypoint) b.operator_vector += out_.waypoint;
  b.operator_active = joystick || waypoint;
  b.autonomy_weight = in.autonomy_weight;
  b.idle_operator_full_autonomy = cfg_.idle_operator_full_autonomy;
  out_.blended = policy.blend(b);
  if (!out_.blended.is_finite()) out_.blended = {};
  out_.reverse = joystick && in.joystick_reverse && std::abs(out_.blended.orientation()) > kPi / 2;
  out_.command = drive_mapper_.map(out_.blended, out_.reverse);
  if (!std::isfinite(out_.command.linear) || !std::isfinite(out_.command.angular)) out_.command = {};
  return out_;
}

}  // namespace usar::controller
