#include "hmi_bridge/core/json_commands.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "common/core/overloaded.h"
#include "common/core/params.h"

namespace usar::bridge {

using nlohmann::json;

namespace {

// Each enum's IDL names, in IDL order (a number names the entry at that index): the parser and
// the writer use the same table.
template <class E>
using Names = std::vector<std::pair<std::string, E>>;

const Names<WaypointAction>& waypoint_actions() {
  static const Names<WaypointAction> n{{"WAYPOINT_ADD", WaypointAction::kAdd},
                                       {"WAYPOINT_CLEAR", WaypointAction::kClear},
                                       {"WAYPOINT_SET_GAIN", WaypointAction::kSetGain}};
  return n;
}
const Names<BehaviourAction>& behaviour_actions() {
  static const Names<BehaviourAction> n{{"BEHAVIOUR_SWITCH", BehaviourAction::kSwitch},
                                        {"BEHAVIOUR_ADD", BehaviourAction::kAdd},
                                        {"BEHAVIOUR_REMOVE", BehaviourAction::kRemove},
                                        {"BEHAVIOUR_ADD_SCHEMA", BehaviourAction::kAddSchema},
                                        {"BEHAVIOUR_REMOVE_SCHEMA", BehaviourAction::kRemoveSchema},
                                        {"BEHAVIOUR_SET_PARAM", BehaviourAction::kSetParam},
                                        {"BEHAVIOUR_SAVE", BehaviourAction::kSave},
                                        {"BEHAVIOUR_LOAD", BehaviourAction::kLoad}};
  return n;
}
const Names<ModeAction>& mode_actions() {
  static const Names<ModeAction> n{{"MODE_ACTION_SET_MODE", ModeAction::kSetMode},
                                   {"MODE_ACTION_SET_WEIGHT", ModeAction::kSetWeight},
                                   {"MODE_ACTION_SET_OVERRIDE", ModeAction::kSetOverride}};
  return n;
}
const Names<controller::Mode>& modes() {
  static const Names<controller::Mode> n{{"MODE_AUTONOMOUS", controller::Mode::kAutonomous},
                                         {"MODE_TELEOPERATED", controller::Mode::kTeleoperated},
                                         {"MODE_WEIGHTED", controller::Mode::kWeighted},
                                         {"MODE_BEHAVIOUR_SWITCHING", controller::Mode::kBehaviourSwitching},
                                         {"MODE_BEHAVIOUR_WEIGHTING", controller::Mode::kBehaviourWeighting}};
  return n;
}
const Names<bool>& stop_actions() {  // EstopCommand::engage
  static const Names<bool> n{{"STOP_ENGAGE", true}, {"STOP_RELEASE", false}};
  return n;
}
const Names<VictimLabel>& victim_labels() {
  static const Names<VictimLabel> n{{"LABEL_UNKNOWN", VictimLabel::kUnknown},
                                    {"LABEL_REAL", VictimLabel::kReal},
                                    {"LABEL_NEGATIVE", VictimLabel::kNegative}};
  return n;
}
const Names<bool>& alert_actions() {  // AlertCommand::acknowledge
  static const Names<bool> n{{"ALERT_ACKNOWLEDGE", true}, {"ALERT_RESOLVE", false}};
  return n;
}

// `e`'s IDL name; a value the table does not have (a malformed CDR enum) as its number.
template <class E>
json name_of(const Names<E>& names, E e) {
  for (const auto& [n, v] : names)
    if (v == e) return n;
  return static_cast<std::int64_t>(e);
}

struct Reader {
  const json& j;
  std::string error;
  std::set<std::string> allowed;

  bool ok() const { return error.empty(); }

  void str(const char* key, std::string& out) {
    allowed.insert(key);
    if (!ok() || !j.contains(key)) return;
    if (!j[key].is_string()) {
      error = std::string("'") + key + "' must be a string";
      return;
    }
    out = j[key].get<std::string>();
  }
  void num(const char* key, double& out) {
    allowed.insert(key);
    if (!ok() || !j.contains(key)) return;
    if (!j[key].is_number()) {
      error = std::string("'") + key + "' must be a number";
      return;
    }
    out = j[key].get<double>();
  }
  void boolean(const char* key, bool& out) {
    allowed.insert(key);
    if (!ok() || !j.contains(key)) return;
    if (!j[key].is_boolean()) {
      error = std::string("'") + key + "' must be true or false";
      return;
    }
    out = j[key].get<bool>();
  }
  template <class U>
  void unsigned_int(const char* key, U& out) {
    allowed.insert(key);
    if (!ok() || !j.contains(key)) return;
    if (!j[key].is_number_unsigned()) {
      error = std::string("'") + key + "' must be a non-negative whole number";
      return;
    }
    out = j[key].get<U>();
  }
  // An enum by IDL name, short name (IDL name without its prefix, lower case) or number.
  template <class E>
  void enumeration(const char* key, E& out, const std::vector<std::pair<std::string, E>>& names, const char* prefix) {
    allowed.insert(key);
    if (!ok() || !j.contains(key)) return;
    const json& v = j[key];
    if (v.is_number_unsigned()) {
      const auto i = v.get<std::uint64_t>();
      if (i < names.size()) {
        out = names[i].second;
        return;
      }
    } else if (v.is_string()) {
      const std::string s = v.get<std::string>();
      for (const auto& [n, e] : names) {
        std::string shortname = n.substr(std::string(prefix).size());
        for (auto& ch : shortname) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        if (s == n || s == shortname) {
          out = e;
          return;
        }
      }
    }
    std::string list;
    for (const auto& [n, e] : names) list += (list.empty() ? "" : ", ") + n;
    error = std::string("'") + key + "' = " + v.dump() + " is not one of " + list;
  }
  void header(CommandHeader& h, bool robot = true) {
    str("command_id", h.command_id);
    str("operator_id", h.operator_id);
    if (robot) str("robot_id", h.robot_id);
  }
  // Called last: refuses fields nobody asked for.
  void finish() {
    if (!ok()) return;
    for (auto it = j.begin(); it != j.end(); ++it)
      if (allowed.count(it.key()) == 0) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        error = "unknown field '" + it.key() + "' (allowed: " + list + ")";
        return;
      }
  }
};

template <class T>
JsonCommand finish(Reader& r, T&& cmd) {
  r.finish();
  if (!r.ok()) return JsonCommandError{r.error};
  return OperatorCommand{std::forward<T>(cmd)};
}


}  // namespace

JsonCommand parse_operator_json(CommandKind kind, std::string_view text) {
  const json j = json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded()) return JsonCommandError{"the message is not valid JSON"};
  if (!j.is_object()) return JsonCommandError{"the message must be a JSON object"};
  Reader r{j, {}, {}};
  if (kind == CommandKind::kSelect) {
    SelectCommand c;
    r.header(c.h);
    return finish(r, std::move(c));
  }
  if (kind == CommandKind::kJoystick) {
    JoystickCommand c;
    r.header(c.h);
    r.num("forward", c.forward);
    r.num("left", c.left);
    r.boolean("released", c.released);
    return finish(r, std::move(c));
  }
  if (kind == CommandKind::kWaypoints) {
    WaypointCommand c;
    r.header(c.h);
    r.enumeration("action", c.action, waypoint_actions(), "WAYPOINT_");
    r.num("gain", c.gain);
    r.allowed.insert("points");
    if (r.ok() && j.contains("points")) {
      if (!j["points"].is_array()) return JsonCommandError{"'points' must be an array of {x, y}"};
      for (const auto& p : j["points"]) {
        if (!p.is_object() || !p.contains("x") || !p.contains("y") || !p["x"].is_number() || !p["y"].is_number() ||
            p.size() != 2)
          return JsonCommandError{"each point must be an object {\"x\": number, \"y\": number}"};
        c.points.emplace_back(p["x"].get<double>(), p["y"].get<double>());
      }
    }
    return finish(r, std::move(c));
  }
  if (kind == CommandKind::kBehaviour) {
    BehaviourCommand c;
    r.header(c.h);
    r.enumeration("action", c.action, behaviour_actions(), "BEHAVIOUR_");
    r.str("behaviour", c.behaviour);
    r.str("schema", c.schema);
    r.str("schema_type", c.schema_type);
    r.str("param", c.param);
    r.num("value", c.value);
    r.str("document", c.document);
    return finish(r, std::move(c));
  }
  if (kind == CommandKind::kMode) {
    ModeCommand c;
    r.header(c.h);
    r.enumeration("action", c.action, mode_actions(), "MODE_ACTION_");
    r.enumeration("mode", c.mode, modes(), "MODE_");
    r.num("autonomy_weight", c.autonomy_weight);
    r.boolean("override_on", c.override_on);
    return finish(r, std::move(c));
  }
  if (kind == CommandKind::kEstop) {
    EstopCommand c;
    r.header(c.h);
    r.enumeration("action", c.engage, stop_actions(), "STOP_");
    return finish(r, std::move(c));
  }
  if (kind == CommandKind::kLabel) {
    LabelCommand c;
    r.header(c.h, false);
    r.unsigned_int("victim_id", c.victim_id);
    r.enumeration("label", c.label, victim_labels(), "LABEL_");
    return finish(r, std::move(c));
  }
  // alert
  AlertCommand c;
  r.header(c.h, false);
  r.unsigned_int("alert_id", c.alert_id);
  r.enumeration("action", c.acknowledge, alert_actions(), "ALERT_");
  r.str("note", c.note);
  return finish(r, std::move(c));
}

nlohmann::json operator_command_json(const OperatorCommand& c) {
  const auto head = [](const CommandHeader& h, bool robot = true) {
    json j{{"command_id", h.command_id}, {"operator_id", h.operator_id}};
    if (robot) j["robot_id"] = h.robot_id;
    return j;
  };
  return std::visit(
      Overloaded{[&](const SelectCommand& x) { return head(x.h); },
                 [&](const JoystickCommand& x) {
                   json j = head(x.h);
                   j["forward"] = x.forward;
                   j["left"] = x.left;
                   j["released"] = x.released;
                   return j;
                 },
                 [&](const WaypointCommand& x) {
                   json j = head(x.h);
                   j["action"] = name_of(waypoint_actions(), x.action);
                   j["points"] = json::array();
                   for (const Vec2& p : x.points) j["points"].push_back({{"x", p.x()}, {"y", p.y()}});
                   j["gain"] = x.gain;
                   return j;
                 },
                 [&](const BehaviourCommand& x) {
                   json j = head(x.h);
                   j["action"] = name_of(behaviour_actions(), x.action);
                   j["behaviour"] = x.behaviour;
                   j["schema"] = x.schema;
                   j["schema_type"] = x.schema_type;
                   j["param"] = x.param;
                   j["value"] = x.value;
                   j["document"] = x.document;
                   return j;
                 },
                 [&](const ModeCommand& x) {
                   json j = head(x.h);
                   j["action"] = name_of(mode_actions(), x.action);
                   j["mode"] = name_of(modes(), x.mode);
                   j["autonomy_weight"] = x.autonomy_weight;
                   j["override_on"] = x.override_on;
                   return j;
                 },
                 [&](const EstopCommand& x) {
                   json j = head(x.h);
                   j["action"] = name_of(stop_actions(), x.engage);
                   return j;
                 },
                 [&](const LabelCommand& x) {
                   json j = head(x.h, false);
                   j["victim_id"] = x.victim_id;
                   j["label"] = name_of(victim_labels(), x.label);
                   return j;
                 },
                 [&](const AlertCommand& x) {
                   json j = head(x.h, false);
                   j["alert_id"] = x.alert_id;
                   j["action"] = name_of(alert_actions(), x.acknowledge);
                   j["note"] = x.note;
                   return j;
                 }},
      c);
}

std::string robot_of_topic(std::string_view t, std::string_view leaf) {
  if (t.size() < 2 || t[0] != '/') return {};
  const std::string suffix = "/" + std::string(leaf);
  if (t.size() <= suffix.size() + 1 || t.substr(t.size() - suffix.size()) != suffix) return {};
  const std::string robot(t.substr(1, t.size() - 1 - suffix.size()));
  for (unsigned char ch : robot)
    if (!(std::isalnum(ch) || ch == '_')) return {};
  return robot;
}

JsonCommand parse_twist_json(std::string_view text, CommandHeader h, double max_linear, double max_angular) {
  const json j = json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) return JsonCommandError{"the message must be a JSON object"};
  if (!j.contains("linear") || !j.contains("angular"))
    return JsonCommandError{"a geometry_msgs/Twist needs 'linear' and 'angular'"};
  auto component = [&](const char* vec, const char* axis) -> double {
    if (!j[vec].is_object() || !j[vec].contains(axis) || !j[vec][axis].is_number()) return 0.0;
    return j[vec][axis].get<double>();
  };
  return OperatorCommand{twist_to_joystick(std::move(h), component("linear", "x"), component("angular", "z"), max_linear,
                                           max_angular)};
}

JsonCommand parse_goal_pose_json(std::string_view text, CommandHeader h) {
  const json j = json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) return JsonCommandError{"the message must be a JSON object"};
  if (!j.contains("pose") || !j["pose"].is_object() || !j["pose"].contains("position"))
    return JsonCommandError{"a geometry_msgs/PoseStamped needs pose.position"};
  const json& p = j["pose"]["position"];
  if (!p.is_object() || !p.contains("x") || !p.contains("y") || !p["x"].is_number() || !p["y"].is_number())
    return JsonCommandError{"pose.position needs numbers x and y"};
  if (h.robot_id.empty()) return JsonCommandError{"no robot is selected: select one before sending a goal pose"};
  WaypointCommand c;
  c.h = std::move(h);
  c.action = WaypointAction::kAdd;
  c.points.emplace_back(p["x"].get<double>(), p["y"].get<double>());
  return OperatorCommand{c};
}

}  // namespace usar::bridge
