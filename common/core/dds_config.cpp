#include "common/core/dds_config.h"

namespace usar {

const char* role_name(Role r) {
  switch (r) {
    case Role::kSensor: return "sensor";
    case Role::kCommand: return "command";
    case Role::kOperator: return "operator";
    case Role::kReply: return "reply";
    case Role::kState: return "state";
    case Role::kMap: return "map";
    case Role::kAlert: return "alert";
    case Role::kConfig: return "config";
    case Role::kClock: return "clock";
    case Role::kRosOut: return "ros_out";
    case Role::kRosIn: return "ros_in";
  }
  return "?";
}

const QosRole& QosRoles::get(Role r) const { return const_cast<QosRoles*>(this)->get(r); }

QosRole& QosRoles::get(Role r) {
  switch (r) {
    case Role::kSensor: return sensor;
    case Role::kCommand: return command;
    case Role::kOperator: return operator_command;
    case Role::kReply: return reply;
    case Role::kState: return state;
    case Role::kMap: return map;
    case Role::kAlert: return alert;
    case Role::kConfig: return config;
    case Role::kClock: return clock;
    case Role::kRosOut: return ros_out;
    case Role::kRosIn: return ros_in;
  }
  return state;
}

}  // namespace usar
