#include "hmi_bridge/core/commands.h"

#include <algorithm>
#include <cmath>

namespace usar::bridge {

const char* kind_name(CommandKind k) {
  switch (k) {
    case CommandKind::kSelect: return "select";
    case CommandKind::kJoystick: return "joystick";
    case CommandKind::kWaypoints: return "waypoint";
    case CommandKind::kBehaviour: return "behaviour";
    case CommandKind::kMode: return "mode";
    case CommandKind::kEstop: return "estop";
    case CommandKind::kLabel: return "label";
    case CommandKind::kAlert: return "alert";
  }
  return "?";
}

const CommandHeader& header(const OperatorCommand& c) {
  return std::visit([](const auto& x) -> const CommandHeader& { return x.h; }, c);
}

CommandKind kind_of(const OperatorCommand& c) { return static_cast<CommandKind>(c.index()); }

std::string interaction_kind(const OperatorCommand& c) {
  struct V {
    std::string operator()(const SelectCommand&) const { return "select_robot"; }
    std::string operator()(const JoystickCommand&) const { return "joystick"; }
    std::string operator()(const WaypointCommand& w) const {
      switch (w.action) {
        case WaypointAction::kAdd: return "waypoint_add";
        case WaypointAction::kClear: return "waypoint_clear";
        case WaypointAction::kSetGain: return "waypoint_gain";
      }
      return "waypoint";
    }
    std::string operator()(const BehaviourCommand& b) const {
      switch (b.action) {
        case BehaviourAction::kSwitch: return "behaviour_switch";
        case BehaviourAction::kAdd: return "behaviour_add";
        case BehaviourAction::kRemove: return "behaviour_remove";
        case BehaviourAction::kAddSchema: return "schema_add";
        case BehaviourAction::kRemoveSchema: return "schema_remove";
        case BehaviourAction::kSetParam: return "param_set";
        case BehaviourAction::kSave: return "behaviour_save";
        case BehaviourAction::kLoad: return "behaviour_load";
      }
      return "behaviour";
    }
    std::string operator()(const ModeCommand& m) const {
      switch (m.action) {
        case ModeAction::kSetMode: return "mode_set";
        case ModeAction::kSetWeight: return "weight_set";
        case ModeAction::kSetOverride: return "override_set";
      }
      return "mode";
    }
    std::string operator()(const EstopCommand& e) const { return e.engage ? "estop_engage" : "estop_release"; }
    std::string operator()(const LabelCommand&) const { return "victim_label"; }
    std::string operator()(const AlertCommand& a) const { return a.acknowledge ? "alert_acknowledge" : "alert_resolve"; }
  };
  return std::visit(V{}, c);
}

Reply accept(const OperatorCommand& c, std::string detail) {
  const auto& h = header(c);
  std::string interaction = interaction_kind(c);
  if (auto* j = std::get_if<JoystickCommand>(&c); j != nullptr && j->released) interaction = "joystick_release";
  return Reply{h.command_id, h.operator_id, kind_name(kind_of(c)), h.robot_id, true, {}, std::move(detail),
               std::move(interaction)};
}

JoystickCommand twist_to_joystick(CommandHeader h, double vx, double wz, double max_linear, double max_angular) {
  JoystickCommand c;
  c.h = std::move(h);
  if (!std::isfinite(vx) || !std::isfinite(wz)) {
    c.forward = vx;
    c.left = wz;
    return c;
  }
  c.forward = std::clamp(vx / max_linear, -1.0, 1.0);
  c.left = std::clamp(wz / max_angular, -1.0, 1.0);
  const double n = std::hypot(c.forward, c.left);
  if (n > 1.0) {
    c.forward /= n;
    c.left /= n;
  }
  c.released = vx == 0.0 && wz == 0.0;
  return c;
}

Reply reject(const OperatorCommand& c, std::string reason) {
  Reply r = accept(c);
  r.accepted = false;
  r.reason = std::move(reason);
  return r;
}

Reply as_replay(Reply verdict) {
  verdict.reason = kReplayPrefix + (verdict.accepted ? std::string("accepted before; not applied again") : verdict.reason);
  return verdict;
}

bool is_replay(const Reply& r) { return r.reason.rfind(kReplayPrefix, 0) == 0; }

}  // namespace usar::bridge
