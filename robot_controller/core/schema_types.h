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

/// The thesis's explore behaviour (5.4) with its default gains: noise 10 with
/// persistence 100 cycles, move-ahead 30, avoid-static-obstacles 2 with an
/// influence of 1.28 m (the thesis's "1280", in millimetres as Player reported
/// laser ranges), move-to-goal 80.
BehaviourConfig thesis_explore_behaviour();

/// Checks a schema's type, gain and parameters; returns readable problems (empty = valid).
std::vector<std::string> check_schema(const SchemaConfig& s);

}  // namespace usar::controller
