#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/core/params.h"
#include "hmi_bridge/core/commands.h"

namespace usar::bridge {

/// What the bridge knows about the fleet, from DDS, to validate commands
/// before any robot sees them.
struct SchemaInstance {
  std::string name;
  std::string type;
};

struct BehaviourInfo {
  std::string name;
  std::vector<SchemaInstance> schemas;
};

struct SchemaTypeRanges {
  std::string type;
  std::vector<ParamSpec> params;  ///< "gain" included
};

struct RobotKnowledge {
  std::string robot_id;
  bool has_behaviours = false;
  std::string active_behaviour;
  std::vector<BehaviourInfo> behaviours;
  std::vector<SchemaTypeRanges> schema_types;

  const BehaviourInfo* behaviour(const std::string& name) const;
  const SchemaTypeRanges* schema_type(const std::string& type) const;
};

struct AlertKnowledge {
  std::uint64_t id = 0;
  std::string robot_id;
  bool open = true;
  bool acknowledged = false;
  std::string acknowledged_by;
};

struct VictimKnowledge {
  std::uint32_t id = 0;
  VictimLabel label = VictimLabel::kUnknown;
};

class FleetKnowledge {
 public:
  /// A robot seen on any per-robot topic.
  void robot_seen(const std::string& robot_id);
  void set_behaviours(RobotKnowledge k);
  void set_arena(double width, double height);
  void set_alert(AlertKnowledge a);
  /// Drops an alert the intervention service retired (unregistered: past its resolved history),
  /// so the bridge keeps no more alerts than the service does. Unknown ids are ignored.
  void forget_alert(std::uint64_t id) { alerts_.erase(id); }
  std::size_t alert_count() const { return alerts_.size(); }
  void set_victim(VictimKnowledge v);

  bool knows_robot(const std::string& id) const { return robots_.count(id) != 0; }
  const RobotKnowledge* robot(const std::string& id) const;
  const std::map<std::string, RobotKnowledge>& robots() const { return robots_; }
  const AlertKnowledge* alert(std::uint64_t id) const;
  const VictimKnowledge* victim(std::uint32_t id) const;
  std::optional<std::pair<double, double>> arena() const { return arena_; }
  /// "robot_1, robot_2" for messages.
  std::string robot_list() const;

 private:
  std::map<std::string, RobotKnowledge> robots_;
  std::map<std::uint64_t, AlertKnowledge> alerts_;
  std::map<std::uint32_t, VictimKnowledge> victims_;
  std::optional<std::pair<double, double>> arena_;
};

struct ValidationLimits {
  std::size_t max_command_bytes = 65536;
  std::size_t max_waypoints = 100;
  std::size_t max_id_length = 128;
  std::size_t max_name_length = 64;
  double arena_margin_m = 0.5;   ///< waypoints this far outside the arena are still accepted
  double max_waypoint_gain = 1000.0;
};

/// Validates a command against the fleet. Returns an empty string when the
/// command may be forwarded, else a sentence saying what is wrong and what is
/// allowed. Pure and cheap; never throws.
std::string validate(const OperatorCommand& c, const FleetKnowledge& fleet, const ValidationLimits& limits);

/// An upper bound of a command's serialized size in bytes (strings and sequences).
std::size_t approximate_size(const OperatorCommand& c);

}  // namespace usar::bridge
