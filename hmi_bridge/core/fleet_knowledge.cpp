#include "hmi_bridge/core/fleet_knowledge.h"

#include <cctype>
#include <cmath>

namespace usar::bridge {

const BehaviourInfo* RobotKnowledge::behaviour(const std::string& name) const {
  for (const auto& b : behaviours)
    if (b.name == name) return &b;
  return nullptr;
}

const SchemaTypeRanges* RobotKnowledge::schema_type(const std::string& type) const {
  for (const auto& t : schema_types)
    if (t.type == type) return &t;
  return nullptr;
}

void FleetKnowledge::robot_seen(const std::string& id) {
  auto& r = robots_[id];
  r.robot_id = id;
}

void FleetKnowledge::set_behaviours(RobotKnowledge k) {
  k.has_behaviours = true;
  const std::string id = k.robot_id;
  robots_[id] = std::move(k);
}

void FleetKnowledge::set_arena(double w, double h) { arena_ = std::make_pair(w, h); }
void FleetKnowledge::set_alert(AlertKnowledge a) { alerts_[a.id] = std::move(a); }
void FleetKnowledge::set_victim(VictimKnowledge v) { victims_[v.id] = v; }

const RobotKnowledge* FleetKnowledge::robot(const std::string& id) const {
  auto it = robots_.find(id);
  return it == robots_.end() ? nullptr : &it->second;
}

const AlertKnowledge* FleetKnowledge::alert(std::uint64_t id) const {
  auto it = alerts_.find(id);
  return it == alerts_.end() ? nullptr : &it->second;
}

const VictimKnowledge* FleetKnowledge::victim(std::uint32_t id) const {
  auto it = victims_.find(id);
  return it == victims_.end() ? nullptr : &it->second;
}

std::string FleetKnowledge::robot_list() const {
  std::string out;
  for (const auto& [id, r] : robots_) out += (out.empty() ? "" : ", ") + id;
  return out.empty() ? "none yet" : out;
}

namespace {

bool printable(const std::string& s) {
  for (unsigned char c : s)
    if (c < 0x20 || c == 0x7f) return false;
  return true;
}

bool is_name(const std::string& s, std::size_t max) {
  if (s.empty() || s.size() > max) return false;
  for (unsigned char c : s)
    if (!(std::isalnum(c) || c == '_' || c == '-')) return false;
  return true;
}

std::string quote(const std::string& s) {
  if (s.size() > 40) return "'" + s.substr(0, 40) + "...'";
  return "'" + s + "'";
}

std::string check_header(const CommandHeader& h, const ValidationLimits& l) {
  if (h.command_id.empty()) return "command_id is empty: every command needs an id so its reply can be matched";
  if (h.command_id.size() > l.max_id_length || !printable(h.command_id))
    return "command_id must be 1.." + std::to_string(l.max_id_length) + " printable characters";
  if (h.operator_id.empty()) return "operator_id is empty: say who sends the command";
  if (h.operator_id.size() > l.max_name_length || !printable(h.operator_id))
    return "operator_id must be 1.." + std::to_string(l.max_name_length) + " printable characters";
  return {};
}

std::string check_robot(const CommandHeader& h, const FleetKnowledge& f, bool allow_all = false) {
  if (allow_all && h.robot_id == "*") return {};
  if (h.robot_id.empty()) return "robot_id is empty (known robots: " + f.robot_list() + ")";
  if (!f.knows_robot(h.robot_id)) return "unknown robot " + quote(h.robot_id) + " (known robots: " + f.robot_list() + ")";
  return {};
}

std::string finite(const char* what, double v) {
  if (!std::isfinite(v)) return std::string(what) + " = " + format_number(v) + " is not a finite number";
  return {};
}

struct Validator {
  const FleetKnowledge& f;
  const ValidationLimits& l;

  std::string operator()(const SelectCommand& c) const { return check_robot(c.h, f); }

  std::string operator()(const JoystickCommand& c) const {
    if (auto e = check_robot(c.h, f); !e.empty()) return e;
    if (auto e = finite("forward", c.forward); !e.empty()) return e;
    if (auto e = finite("left", c.left); !e.empty()) return e;
    if (std::hypot(c.forward, c.left) > 1.0 + 1e-9)
      return "joystick (" + format_number(c.forward) + ", " + format_number(c.left) +
             ") is outside the unit disc (allowed: forward^2 + left^2 <= 1)";
    return {};
  }

  std::string operator()(const WaypointCommand& c) const {
    if (auto e = check_robot(c.h, f); !e.empty()) return e;
    switch (c.action) {
      case WaypointAction::kAdd: {
        if (c.points.empty()) return "WAYPOINT_ADD needs at least one point";
        if (c.points.size() > l.max_waypoints)
          return std::to_string(c.points.size()) + " waypoints in one command; at most " +
                 std::to_string(l.max_waypoints) + " allowed";
        for (std::size_t i = 0; i < c.points.size(); ++i) {
          const Vec2& p = c.points[i];
          if (!std::isfinite(p.x()) || !std::isfinite(p.y()))
            return "waypoint " + std::to_string(i) + " (" + format_number(p.x()) + ", " + format_number(p.y()) +
                   ") is not a finite point";
          if (auto a = f.arena()) {
            const double m = l.arena_margin_m;
            if (p.x() < -m || p.y() < -m || p.x() > a->first + m || p.y() > a->second + m)
              return "waypoint " + std::to_string(i) + " (" + format_number(p.x()) + ", " + format_number(p.y()) +
                     ") is outside the arena (0 .. " + format_number(a->first) + ", 0 .. " + format_number(a->second) +
                     " m)";
          }
        }
        return {};
      }
      case WaypointAction::kClear: return {};
      case WaypointAction::kSetGain:
        if (auto e = finite("gain", c.gain); !e.empty()) return e;
        if (c.gain < 0 || c.gain > l.max_waypoint_gain)
          return "waypoint gain " + format_number(c.gain) + " is out of range (allowed: 0 .. " +
                 format_number(l.max_waypoint_gain) + ")";
        return {};
    }
    return "unknown waypoint action";
  }

  std::string operator()(const BehaviourCommand& c) const {
    if (auto e = check_robot(c.h, f); !e.empty()) return e;
    const RobotKnowledge* r = f.robot(c.h.robot_id);
    if (!r->has_behaviours) return c.h.robot_id + " has not published its behaviours yet; try again shortly";
    auto behaviours = [&] {
      std::string s;
      for (const auto& b : r->behaviours) s += (s.empty() ? "" : ", ") + b.name;
      return s.empty() ? std::string("none") : s;
    };
    auto need_behaviour = [&]() -> const BehaviourInfo* { return r->behaviour(c.behaviour); };
    auto no_behaviour = [&] {
      return "robot " + c.h.robot_id + " has no behaviour " + quote(c.behaviour) + " (it has: " + behaviours() + ")";
    };
    switch (c.action) {
      case BehaviourAction::kSwitch:
        if (!need_behaviour()) return no_behaviour();
        return {};
      case BehaviourAction::kAdd:
        if (!is_name(c.behaviour, l.max_name_length))
          return "behaviour name " + quote(c.behaviour) + " must be 1.." + std::to_string(l.max_name_length) +
                 " letters, digits, '_' or '-'";
        if (need_behaviour()) return "robot " + c.h.robot_id + " already has a behaviour " + quote(c.behaviour);
        if (c.document.size() > l.max_command_bytes) return "behaviour document too large";
        return {};
      case BehaviourAction::kRemove:
        if (!need_behaviour()) return no_behaviour();
        if (c.behaviour == r->active_behaviour)
          return "behaviour " + quote(c.behaviour) + " is active on " + c.h.robot_id + "; switch to another first";
        return {};
      case BehaviourAction::kAddSchema: {
        const BehaviourInfo* b = need_behaviour();
        if (!b) return no_behaviour();
        if (!is_name(c.schema, l.max_name_length))
          return "schema name " + quote(c.schema) + " must be 1.." + std::to_string(l.max_name_length) +
                 " letters, digits, '_' or '-'";
        for (const auto& s : b->schemas)
          if (s.name == c.schema) return "behaviour " + quote(c.behaviour) + " already has a schema " + quote(c.schema);
        if (!r->schema_type(c.schema_type)) {
          std::string types;
          for (const auto& t : r->schema_types) types += (types.empty() ? "" : ", ") + t.type;
          return "unknown schema type " + quote(c.schema_type) + " (allowed: " + types + ")";
        }
        return {};
      }
      case BehaviourAction::kRemoveSchema:
      case BehaviourAction::kSetParam: {
        const BehaviourInfo* b = need_behaviour();
        if (!b) return no_behaviour();
        const SchemaInstance* s = nullptr;
        for (const auto& x : b->schemas)
          if (x.name == c.schema) s = &x;
        if (!s) {
          std::string names;
          for (const auto& x : b->schemas) names += (names.empty() ? "" : ", ") + x.name;
          return "behaviour " + quote(c.behaviour) + " has no schema " + quote(c.schema) +
                 " (it has: " + (names.empty() ? "none" : names) + ")";
        }
        if (c.action == BehaviourAction::kRemoveSchema) return {};
        const SchemaTypeRanges* t = r->schema_type(s->type);
        if (!t) return "schema type " + quote(s->type) + " is not described by " + c.h.robot_id;
        const ParamSpec* spec = find_spec(t->params, c.param);
        if (!spec)
          return "schema " + quote(c.schema) + " (" + s->type + ") has no parameter " + quote(c.param) +
                 " (allowed: " + spec_names(t->params) + ")";
        return check_param(*spec, c.value);
      }
      case BehaviourAction::kSave: return {};
      case BehaviourAction::kLoad:
        if (c.document.empty()) return "BEHAVIOUR_LOAD needs a YAML document";
        return {};
    }
    return "unknown behaviour action";
  }

  std::string operator()(const ModeCommand& c) const {
    if (auto e = check_robot(c.h, f); !e.empty()) return e;
    if (c.action == ModeAction::kSetWeight) {
      if (auto e = finite("autonomy_weight", c.autonomy_weight); !e.empty()) return e;
      if (c.autonomy_weight < 0 || c.autonomy_weight > 1)
        return "autonomy_weight " + format_number(c.autonomy_weight) + " is out of range (allowed: 0 .. 1)";
    }
    return {};
  }

  std::string operator()(const EstopCommand& c) const { return check_robot(c.h, f, true); }

  std::string operator()(const LabelCommand& c) const {
    if (c.label == VictimLabel::kUnknown) return "a label must be LABEL_REAL or LABEL_NEGATIVE";
    if (!f.victim(c.victim_id))
      return "no victim " + std::to_string(c.victim_id) + " in the registry: no robot has seen it";
    return {};
  }

  std::string operator()(const AlertCommand& c) const {
    const AlertKnowledge* a = f.alert(c.alert_id);
    if (!a) return "no alert " + std::to_string(c.alert_id);
    if (!a->open) return "alert " + std::to_string(c.alert_id) + " is already resolved";
    if (c.acknowledge && a->acknowledged)
      return "alert " + std::to_string(c.alert_id) + " is already acknowledged by " + a->acknowledged_by;
    if (c.note.size() > l.max_command_bytes) return "note too large";
    return {};
  }
};

}  // namespace

std::size_t approximate_size(const OperatorCommand& c) {
  const auto& h = header(c);
  std::size_t n = 64 + h.command_id.size() + h.operator_id.size() + h.robot_id.size();
  if (auto* w = std::get_if<WaypointCommand>(&c)) n += 16 * w->points.size();
  if (auto* b = std::get_if<BehaviourCommand>(&c))
    n += b->behaviour.size() + b->schema.size() + b->schema_type.size() + b->param.size() + b->document.size();
  if (auto* a = std::get_if<AlertCommand>(&c)) n += a->note.size();
  return n;
}

std::string validate(const OperatorCommand& c, const FleetKnowledge& fleet, const ValidationLimits& limits) {
  const std::size_t size = approximate_size(c);
  if (size > limits.max_command_bytes)
    return "command is about " + std::to_string(size) + " bytes; at most " + std::to_string(limits.max_command_bytes) +
           " allowed";
  if (auto e = check_header(header(c), limits); !e.empty()) return e;
  return std::visit(Validator{fleet, limits}, c);
}

}  // namespace usar::bridge
