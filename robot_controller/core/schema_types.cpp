#include "robot_controller/core/schema_types.h"

#include <cctype>

namespace usar::controller {

const std::vector<SchemaTypeInfo>& schema_types() {
  static const std::vector<SchemaTypeInfo> kTypes = {
      {"move_ahead",
       "Urges the robot straight ahead: magnitude 1, orientation 0 (thesis eq. 4.1).",
       {"gain", 30.0, 0.0, 1000.0, "", "priority of this schema"},
       {}},
      {"noise",
       "A random world-frame heading held for `persistence` cycles, magnitude 1 (thesis eq. 4.2); helps escape local minima.",
       {"gain", 10.0, 0.0, 1000.0, "", "priority of this schema"},
       {{"persistence", 100.0, 1.0, 100000.0, "cycles", "cycles a random heading is held", true}}},
      {"move_to_goal",
       "Towards the current point of interest (object of interest, waypoint or unexplored frontier) with magnitude 1/d, d in m (thesis eq. 4.3).",
       {"gain", 80.0, 0.0, 1000.0, "", "priority of this schema"},
       {{"min_distance", 0.25, 0.01, 10.0, "m", "distances below this count as this (bounds 1/d)"}}},
      {"avoid_static_obstacles",
       "Sum of repulsions from every laser return inside `influence`, each falling linearly from 1 at `safety_margin` to 0 at `influence` (thesis eq. 4.4-4.7, corrected).",
       {"gain", 2.0, 0.0, 1000.0, "", "priority of this schema"},
       {{"influence", 1.28, 0.05, 20.0, "m", "returns closer than this repel (thesis: 1280 mm)"},
        {"safety_margin", 0.3, 0.0, 5.0, "m", "returns at or inside this distance repel with full strength"},
        {"exponent", 2.0, 0.5, 4.0, "", "shape of the fall-off between safety_margin and influence (1 linear, 2 quadratic)"}}},
  };
  return kTypes;
}

const SchemaTypeInfo* find_schema_type(const std::string& type) {
  for (const auto& t : schema_types())
    if (t.type == type) return &t;
  return nullptr;
}

std::string schema_type_names() {
  std::string known;
  for (const auto& t : schema_types()) known += (known.empty() ? "" : ", ") + t.type;
  return known;
}

SchemaConfig default_schema(const std::string& name, const std::string& type) {
  const SchemaTypeInfo* info = find_schema_type(type);
  SchemaConfig s;
  s.name = name;
  s.type = type;
  if (info != nullptr) {
    s.gain = info->gain.default_value;
    s.params = ParamSet::defaults(info->params);
  }
  return s;
}

BehaviourConfig thesis_explore_behaviour() {
  BehaviourConfig b;
  b.name = "explore";
  for (const char* type : {"noise", "move_ahead", "avoid_static_obstacles", "move_to_goal"})
    b.schemas.push_back(default_schema(type, type));
  return b;
}

BehaviourConfig approach_behaviour() {
  BehaviourConfig b;
  b.name = "approach";
  b.schemas.push_back(default_schema("move_to_goal", "move_to_goal"));
  SchemaConfig avoid = default_schema("avoid_static_obstacles", "avoid_static_obstacles");
  avoid.params.set("influence", 0.8);
  b.schemas.push_back(avoid);
  SchemaConfig ahead = default_schema("move_ahead", "move_ahead");
  ahead.gain = 5.0;
  b.schemas.push_back(ahead);
  SchemaConfig noise = default_schema("noise", "noise");
  noise.gain = 5.0;
  noise.params.set("persistence", 30);
  b.schemas.push_back(noise);
  return b;
}

std::vector<BehaviourConfig> builtin_behaviours() { return {thesis_explore_behaviour(), approach_behaviour()}; }

std::vector<std::string> check_schema(const SchemaConfig& s) {
  std::vector<std::string> errors;
  if (!valid_name(s.name)) errors.push_back("schema name '" + s.name + "' is not 1-64 of [A-Za-z0-9_-]");
  const SchemaTypeInfo* info = find_schema_type(s.type);
  if (info == nullptr) {
    errors.push_back("unknown schema type '" + s.type + "' (allowed: " + schema_type_names() + ")");
    return errors;
  }
  if (auto e = check_param(info->gain, s.gain); !e.empty()) errors.push_back(e);
  for (auto& e : check_params(info->params, s.params)) errors.push_back(std::move(e));
  return errors;
}

bool valid_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

}  // namespace usar::controller
