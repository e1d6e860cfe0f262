#pragma once

#include <string>
#include <vector>

#include "common/core/params.h"
#include "robot_controller/core/controller_config.h"

namespace usar::controller {

/// What a motor schema type is and which parameters it takes. The gain is
/// described separately because every schema has one.
struct SchemaTypeInfo {
  std::string type;
  std::string description;
  ParamSpec gain;
  std::vector<ParamSpec> params;
};

/// Every motor schema type the controller knows, in a stable order.
const std::vector<SchemaTypeInfo>& schema_types();

/// The type named `type`, or nullptr.
const SchemaTypeInfo* find_schema_type(const std::string& type);

/// "a, b, c": the known schema types, for messages.
std::string schema_type_names();

/// A schema of `type` with its default gain and parameters (type must exist).
SchemaConfig default_schema(const std::string& name, const std::string& type);

/// The thesis's explore behaviour (5.4) with its default gains: noise 10 with
/// persistence 100 cycles, move-ahead 30, avoid-static-obstacles 2 with an
/// influence of 1.28 m (the thesis's "1280", in millimetres as Player reported
/// laser ranges), move-to-goal 80 (magnitude 1/d, d in metres).
BehaviourConfig thesis_explore_behaviour();

/// The approach behaviour (thesis 5.4: "approaching an object that resembles a
/// victim in order to identify it"; the thesis gives no gains for it):
/// move-to-goal 80, avoid-static-obstacles 2 with influence 0.8 m (victims
/// stand >= 0.6 m from obstacles, so the full 1.28 m would keep the robot out
/// of its 1 m classification range), move-ahead 5; no noise.
BehaviourConfig approach_behaviour();

/// The built-in behaviours: explore, approach.
std::vector<BehaviourConfig> builtin_behaviours();

/// Checks a schema's type, gain and parameters; returns readable problems (empty = valid).
std::vector<std::string> check_schema(const SchemaConfig& s);

/// True if `name` can name a behaviour or schema: 1-64 of [A-Za-z0-9_-].
bool valid_name(const std::string& name);

}  // namespace usar::controller
