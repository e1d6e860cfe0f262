// Writes the CDR seed corpus of the operator_cdr fuzz target: one file per operator IDL
// type, a type-selector byte then the CDR a DDS writer sends (to_msg() of real commands).
// Usage: fuzz_cdr_seeds DIR
#include <usar_idl/operatorPubSubTypes.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "hmi_bridge/convert/bridge_convert.h"
#include "tests/fuzz/targets/cdr_codec.h"

namespace {

namespace msg = usar_msgs::msg::dds_;
using namespace usar::bridge;

template <class PubSub, class Msg>
void write(const std::string& dir, const std::string& name, std::uint8_t selector, const Msg& m) {
  std::ofstream out(dir + "/" + name, std::ios::binary | std::ios::trunc);
  out << static_cast<char>(selector) << usar::fuzz::cdr_encode<PubSub, Msg>(m);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_cdr_seeds DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  const CommandHeader h{"op-1", "op", "robot_1"};
  write<msg::SelectRobot_PubSubType>(dir, "select", 0, to_msg(SelectCommand{h}));
  JoystickCommand j;
  j.h = h;
  j.forward = 0.5;
  j.left = -0.25;
  write<msg::JoystickCommand_PubSubType>(dir, "joystick", 1, to_msg(j));
  WaypointCommand w;
  w.h = h;
  w.action = usar::WaypointAction::kAdd;
  w.points = {usar::Vec2(1.5, 2.0), usar::Vec2(4.0, 3.0)};
  write<msg::WaypointCommand_PubSubType>(dir, "waypoint_add", 2, to_msg(w));
  BehaviourCommand b;
  b.h = h;
  b.action = usar::BehaviourAction::kSetParam;
  b.behaviour = "explore";
  b.schema = "avoid";
  b.param = "gain";
  b.value = 2.0;
  write<msg::BehaviourCommand_PubSubType>(dir, "behaviour_set_param", 3, to_msg(b));
  ModeCommand mo;
  mo.h = h;
  mo.action = usar::ModeAction::kSetWeight;
  mo.autonomy_weight = 0.5;
  write<msg::ModeCommand_PubSubType>(dir, "mode_weight", 4, to_msg(mo));
  EstopCommand e;
  e.h = {"op-2", "op", "*"};
  e.engage = true;
  write<msg::EmergencyStop_PubSubType>(dir, "estop_all", 5, to_msg(e));
  LabelCommand l;
  l.h = {"op-3", "op", ""};
  l.victim_id = 1;
  l.label = usar::VictimLabel::kReal;
  write<msg::VictimLabelCommand_PubSubType>(dir, "label", 6, to_msg(l));
  AlertCommand a;
  a.h = {"op-4", "op", ""};
  a.alert_id = 7;
  a.note = "seen";
  write<msg::AlertCommand_PubSubType>(dir, "alert_ack", 7, to_msg(a));
  Reply r;
  r.command_id = "op-1";
  r.operator_id = "op";
  r.command_kind = "waypoint";
  r.robot_id = "robot_1";
  r.reason = "outside the arena";
  write<msg::CommandReply_PubSubType>(dir, "reply", 8, to_msg(r, usar::SimTime::from_seconds(12.5)));
  msg::InteractionCount_ ic;
  ic.robot_id("robot_1");
  ic.kind("waypoint_add");
  ic.count(3);
  write<msg::InteractionCount_PubSubType>(dir, "interaction_count", 9, ic);
  InteractionCounter::Snapshot s;
  s.operator_id = "op";
  write<msg::InteractionCounts_PubSubType>(dir, "interaction_counts", 10, to_msg(s, usar::SimTime::from_seconds(12.5)));
  return 0;
}
