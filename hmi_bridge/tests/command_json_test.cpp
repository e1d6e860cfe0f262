// The canonical form of an operator command (operator_command_json, hmi_bridge/core/json_commands.h)
// and the digest taken over it (command_digest, command_ledger.h): the form has exactly the IDL
// struct's fields (read from idl/usar_msgs/operator.idl, so a field added there and not here
// fails), parse_operator_json reads it back, and every field of every command type changes the
// digest while the command id does not.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "hmi_bridge/core/command_ledger.h"
#include "hmi_bridge/core/json_commands.h"

namespace usar::bridge {
namespace {

using Change = std::function<void(OperatorCommand&)>;

template <class T, class F>
Change on(F f) {
  return [f](OperatorCommand& c) { f(std::get<T>(c)); };
}

// One command of each type with every field away from its default, and per JSON field a change
// of that field alone.
struct Case {
  const char* idl_struct;
  OperatorCommand command;
  std::map<std::string, Change> changes;
};

template <class T>
std::map<std::string, Change> header_changes(bool robot = true) {
  std::map<std::string, Change> m{{"operator_id", on<T>([](T& x) { x.h.operator_id = "bob"; })}};
  if (robot) m["robot_id"] = on<T>([](T& x) { x.h.robot_id = "robot_3"; });
  return m;
}

template <class T>
std::map<std::string, Change> with(std::map<std::string, Change> m, std::map<std::string, Change> more) {
  m.insert(more.begin(), more.end());
  return m;
}

std::vector<Case> every_command_type() {
  return {
      {"SelectRobot_", SelectCommand{{"id-1", "alice", "robot_1"}}, header_changes<SelectCommand>()},
      {"JoystickCommand_", JoystickCommand{{"id-1", "alice", "robot_1"}, 0.5, -0.25, true},
       with<JoystickCommand>(header_changes<JoystickCommand>(),
                             {{"forward", on<JoystickCommand>([](auto& x) { x.forward = 0.5000001; })},
                              {"left", on<JoystickCommand>([](auto& x) { x.left = 0.25; })},
                              {"released", on<JoystickCommand>([](auto& x) { x.released = false; })}})},
      {"WaypointCommand_", WaypointCommand{{"id-1", "alice", "robot_1"}, WaypointAction::kSetGain, {Vec2(1, 2), Vec2(3, 4)}, 0.5},
       with<WaypointCommand>(header_changes<WaypointCommand>(),
                             {{"action", on<WaypointCommand>([](auto& x) { x.action = WaypointAction::kClear; })},
                              {"points", on<WaypointCommand>([](auto& x) { x.points[1] = Vec2(3, 4.000001); })},
                              {"gain", on<WaypointCommand>([](auto& x) { x.gain = 0.25; })}})},
      {"BehaviourCommand_",
       BehaviourCommand{{"id-1", "alice", "robot_1"}, BehaviourAction::kSetParam, "explore", "avoid", "avoid_obstacles",
                        "gain", 1.5, "doc"},
       with<BehaviourCommand>(header_changes<BehaviourCommand>(),
                              {{"action", on<BehaviourCommand>([](auto& x) { x.action = BehaviourAction::kAddSchema; })},
                               {"behaviour", on<BehaviourCommand>([](auto& x) { x.behaviour = "return"; })},
                               {"schema", on<BehaviourCommand>([](auto& x) { x.schema = "avoid2"; })},
                               {"schema_type", on<BehaviourCommand>([](auto& x) { x.schema_type = "move_to_goal"; })},
                               {"param", on<BehaviourCommand>([](auto& x) { x.param = "radius"; })},
                               {"value", on<BehaviourCommand>([](auto& x) { x.value = 2.5; })},
                               {"document", on<BehaviourCommand>([](auto& x) { x.document = "doc2"; })}})},
      {"ModeCommand_",
       ModeCommand{{"id-1", "alice", "robot_1"}, ModeAction::kSetOverride, controller::Mode::kTeleoperated, 0.7, true},
       with<ModeCommand>(header_changes<ModeCommand>(),
                         {{"action", on<ModeCommand>([](auto& x) { x.action = ModeAction::kSetMode; })},
                          {"mode", on<ModeCommand>([](auto& x) { x.mode = controller::Mode::kBehaviourWeighting; })},
                          {"autonomy_weight", on<ModeCommand>([](auto& x) { x.autonomy_weight = 0.3; })},
                          {"override_on", on<ModeCommand>([](auto& x) { x.override_on = false; })}})},
      {"EmergencyStop_", EstopCommand{{"id-1", "alice", "*"}, false},
       with<EstopCommand>(header_changes<EstopCommand>(),
                          {{"action", on<EstopCommand>([](auto& x) { x.engage = true; })}})},
      {"VictimLabelCommand_", LabelCommand{{"id-1", "alice", ""}, 7, VictimLabel::kNegative},
       with<LabelCommand>(header_changes<LabelCommand>(false),
                          {{"victim_id", on<LabelCommand>([](auto& x) { x.victim_id = 8; })},
                           {"label", on<LabelCommand>([](auto& x) { x.label = VictimLabel::kReal; })}})},
      {"AlertCommand_", AlertCommand{{"id-1", "alice", ""}, 12, false, "seen"},
       with<AlertCommand>(header_changes<AlertCommand>(false),
                          {{"alert_id", on<AlertCommand>([](auto& x) { x.alert_id = 13; })},
                           {"action", on<AlertCommand>([](auto& x) { x.acknowledge = true; })},
                           {"note", on<AlertCommand>([](auto& x) { x.note = "seen twice"; })}})},
  };
}

std::set<std::string> keys(const nlohmann::json& j) {
  std::set<std::string> out;
  for (auto it = j.begin(); it != j.end(); ++it) out.insert(it.key());
  return out;
}

// The member names of each struct of an IDL file.
std::map<std::string, std::set<std::string>> idl_members(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = std::regex_replace(ss.str(), std::regex("//[^\n]*"), "");
  std::map<std::string, std::set<std::string>> out;
  const std::regex st(R"(struct\s+(\w+)\s*\{([^}]*)\})");
  const std::regex member(R"((\w+)\s*;)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), st); it != std::sregex_iterator(); ++it) {
    const std::string body = (*it)[2];
    auto& m = out[(*it)[1]];
    for (auto f = std::sregex_iterator(body.begin(), body.end(), member); f != std::sregex_iterator(); ++f)
      m.insert((*f)[1]);
  }
  return out;
}

TEST(CommandJson, HasExactlyTheFieldsOfItsIdlStruct) {
  const auto idl = idl_members(USAR_OPERATOR_IDL);
  ASSERT_TRUE(idl.count("JoystickCommand_")) << "the IDL was read";
  EXPECT_EQ(idl.at("JoystickCommand_"), (std::set<std::string>{"command_id", "operator_id", "robot_id", "forward", "left", "released"}));
  for (const Case& c : every_command_type()) {
    ASSERT_TRUE(idl.count(c.idl_struct)) << c.idl_struct;
    EXPECT_EQ(keys(operator_command_json(c.command)), idl.at(c.idl_struct)) << c.idl_struct;
  }
}

TEST(CommandJson, ParseOperatorJsonReadsItBackIntoTheSameCommand) {
  for (const Case& c : every_command_type()) {
    const nlohmann::json j = operator_command_json(c.command);
    const JsonCommand back = parse_operator_json(kind_of(c.command), j.dump());
    ASSERT_TRUE(std::holds_alternative<OperatorCommand>(back))
        << c.idl_struct << ": " << std::get<JsonCommandError>(back).reason << " in " << j.dump();
    EXPECT_EQ(operator_command_json(std::get<OperatorCommand>(back)), j) << c.idl_struct;
    EXPECT_EQ(kind_of(std::get<OperatorCommand>(back)), kind_of(c.command));
  }
}

TEST(CommandDigest, EveryFieldOfEveryCommandTypeChangesItTheCommandIdDoesNot) {
  std::set<std::string> all;
  for (const Case& c : every_command_type()) {
    const std::string base = command_digest(c.command);
    EXPECT_EQ(base.size(), 16u);
    EXPECT_TRUE(all.insert(base).second) << c.idl_struct << ": the same digest as another command type's";
    OperatorCommand renamed = c.command;
    std::visit([](auto& x) { x.h.command_id = "id-2"; }, renamed);
    EXPECT_EQ(command_digest(renamed), base) << c.idl_struct;
    // Every field but the id has a change here: a field added to the form and not to this test fails.
    std::set<std::string> fields = keys(operator_command_json(c.command));
    fields.erase("command_id");
    std::set<std::string> changed;
    for (const auto& [field, change] : c.changes) changed.insert(field);
    EXPECT_EQ(changed, fields) << c.idl_struct;
    for (const auto& [field, change] : c.changes) {
      OperatorCommand x = c.command;
      change(x);
      const nlohmann::json before = operator_command_json(c.command), after = operator_command_json(x);
      EXPECT_NE(before.at(field), after.at(field)) << c.idl_struct << "." << field << ": the change changes it";
      nlohmann::json rest = after;
      rest[field] = before.at(field);
      EXPECT_EQ(rest, before) << c.idl_struct << "." << field << ": and nothing else";
      const std::string d = command_digest(x);
      EXPECT_NE(d, base) << c.idl_struct << "." << field;
      EXPECT_TRUE(all.insert(d).second) << c.idl_struct << "." << field << ": a digest seen before";
    }
  }
}

TEST(CommandDigest, IsThatOfTheCanonicalFormAndOfNoOtherVersion) {
  // w-1 of the version-1 journal in bridge_journal_test (the hand-written form): this version's
  // digest differs, which is why the journal names the version.
  const WaypointCommand w{{"w-1", "alice", "robot_2"}, WaypointAction::kAdd, {Vec2(3, 3)}, 0};
  EXPECT_NE(command_digest(w), "48756264ddd23112");
  EXPECT_EQ(kCommandDigestVersion, 2);
}

}  // namespace
}  // namespace usar::bridge
