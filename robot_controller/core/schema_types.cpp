#include "robot_controller/core/schema_types.h"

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
       "Towards the current point of interest (object of interest, waypoint or unexplored frontier) with magnitude 1/d (thesis eq. 4.3).",
       {"gain", 80.0, 0.0, 1000.0, "", "priority of this schema"},
       {{"min_distance", 0.25, 0.01, 10.0, "m", "distances below this count as this (bounds 1/d)"}}},
      {"avoid_static_obstacles",
       "Sum of repulsions from every laser return inside `influence`, each falling with distance (thesis eq. 4.4-4.7, corrected).",
       {"gain", 2.0, 0.0, 1000.0, "", "priority of this schema"},
       {{"influence", 1.28, 0.05, 20.0, "m", "returns closer than this repel"},
        {"safety_margin", 0.2, 0.0, 5.0, "m", "returns at or inside this distance repel with full strength"}}},
  };
  return kTypes;
}

const SchemaTypeInfo* find_schema_type(const std::string& type) {
  for (const auto& t : schema_types())
    if (t.type == type) return &t;
  return nullptr;
}

BehaviourConfig thesis_explore_behaviour() {
  BehaviourConfig b;
  b.name = "explore";
  for (const char* type : {"noise", "move_ahead", "avoid_static_obstacles", "move_to_goal"}) {
    const SchemaTypeInfo* info = find_schema_type(type);
    SchemaConfig s;
    s.name = type;
    s.type = type;
    s.gain = info->gain.default_value;
    s.params = ParamSet::defaults(info->params);
    b.schemas.push_back(std::move(s));
  }
  return b;
}

std::vector<std::string> check_schema(const SchemaConfig& s) {
  std::vector<std::string> errors;
  const SchemaTypeInfo* info = find_schema_type(s.type);
  if (info == nullptr) {
    std::string known;
    for (const auto& t : schema_types()) known += (known.empty() ? "" : ", ") + t.type;
    errors.push_back("unknown schema type '" + s.type + "' (allowed: " + known + ")");
    return errors;
  }
  if (auto e = check_param(info->gain, s.gain); !e.empty()) errors.push_back(e);
  for (auto& e : check_params(info->params, s.params)) errors.push_back(std::move(e));
  return errors;
}

}  // namespace usar::controller
