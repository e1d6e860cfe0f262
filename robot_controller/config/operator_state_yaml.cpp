#include "robot_controller/config/operator_state_yaml.h"

#include <yaml-cpp/yaml.h>

#include "common/config/yaml_reader.h"
#include "robot_controller/config/behaviour_yaml.h"
#include "robot_controller/config/controller_config_yaml.h"

namespace usar::controller {

std::string operator_state_to_yaml(const std::string& robot_id, const OperatorState& s) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "robot" << YAML::Value << robot_id;
  out << YAML::Key << "mode" << YAML::Value << mode_name(s.mode);
  out << YAML::Key << "autonomy_weight" << YAML::Value << s.autonomy_weight;
  out << YAML::Key << "override" << YAML::Value << s.override_on;
  out << YAML::Key << "emergency_stop" << YAML::Value << s.emergency_stopped;
  out << YAML::Key << "waypoint_gain" << YAML::Value << s.waypoint_gain;
  out << YAML::Key << "waypoints_xy" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const Vec2& p : s.waypoints) out << p.x() << p.y();
  out << YAML::EndSeq << YAML::EndMap;
  // Two block mappings one after the other are one mapping: the behaviour set is written by
  // the one writer of behaviour sets.
  return std::string(out.c_str()) + "\n" + behaviour_set_to_yaml(s.active_behaviour, s.behaviours);
}

ParsedOperatorState parse_operator_state(const std::string& text, const std::string& source) {
  ParsedOperatorState out;
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    out.error = source + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                ": YAML syntax error: " + e.msg;
    return out;
  }
  if (!node.IsMap()) {
    out.error = source + ": expected a YAML mapping" + (node.IsNull() ? " (the file is empty)" : "");
    return out;
  }
  config::Errors errors;
  {
    config::MapReader m(node, source, "", errors);
    OperatorState& s = out.state;
    for (const char* key : {"robot", "mode", "autonomy_weight", "override", "emergency_stop", "waypoint_gain",
                            "waypoints_xy", "active", "behaviours"})
      if (!m.has(key)) m.error(key, "missing (the file is not a whole operator state)");
    m.get("robot", out.robot_id);
    m.get_enum<Mode>("mode", s.mode, mode_names());
    m.get("autonomy_weight", s.autonomy_weight, config::Range{0.0, 1.0});
    m.get("override", s.override_on);
    m.get("emergency_stop", s.emergency_stopped);
    m.get("waypoint_gain", s.waypoint_gain, config::Range{0.0, 1000.0});
    std::vector<double> xy;
    m.get("waypoints_xy", xy, config::Range{-1e6, 1e6, "m"});
    if (xy.size() % 2 != 0)
      m.error("waypoints_xy", std::to_string(xy.size()) + " numbers: expected pairs x, y");
    for (std::size_t i = 0; i + 1 < xy.size(); i += 2) s.waypoints.emplace_back(xy[i], xy[i + 1]);
    m.get("active", s.active_behaviour);
    read_behaviours(m, s.behaviours);
  }
  out.ok = errors.empty();
  if (!out.ok) {
    out.error = errors.to_string();
    if (!out.error.empty() && out.error.back() == '\n') out.error.pop_back();
  }
  return out;
}

}  // namespace usar::controller
