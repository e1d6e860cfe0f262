// The controller's YAML: behaviour sets saved and loaded (BEHAVIOUR_SAVE /
// BEHAVIOUR_LOAD / BEHAVIOUR_ADD documents) and the profile section's keys.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include "robot_controller/config/behaviour_yaml.h"
#include "robot_controller/config/controller_config_yaml.h"
#include "robot_controller/core/schema_types.h"

namespace usar::controller {
namespace {

bool equal(const std::vector<BehaviourConfig>& a, const std::vector<BehaviourConfig>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].name != b[i].name || a[i].schemas.size() != b[i].schemas.size()) return false;
    for (std::size_t k = 0; k < a[i].schemas.size(); ++k) {
      const auto &x = a[i].schemas[k], &y = b[i].schemas[k];
      if (x.name != y.name || x.type != y.type || x.gain != y.gain) return false;
      for (const auto& p : x.params.values())
        if (y.params.get(p.name) != p.value) return false;
    }
  }
  return true;
}

TEST(BehaviourYaml, SavedSetsLoadBackUnchanged) {
  auto set = builtin_behaviours();
  set[0].schemas[2].params.set("influence", 0.95);
  set[0].schemas[1].gain = 12.5;
  const std::string yaml = behaviour_set_to_yaml("approach", set);
  const ParsedBehaviours back = parse_behaviour_set(yaml, "saved");
  ASSERT_TRUE(back.ok) << back.error << "\n" << yaml;
  EXPECT_EQ(back.active, "approach");
  EXPECT_TRUE(equal(back.behaviours, set)) << yaml;
}

TEST(BehaviourYaml, LoadIsStrictAndSaysWhereAndWhat) {
  const ParsedBehaviours bad = parse_behaviour_set(
      "active: explore\n"
      "behaviours:\n"
      "  explore:\n"
      "    schemas:\n"
      "      ahead: {type: move_ahead, gain: -4}\n"
      "      avoid: {type: avoid_static_obstacles, params: {influense: 1.0}}\n"
      "      jump: {type: teleport}\n",
      "BEHAVIOUR_LOAD document");
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.error.find("BEHAVIOUR_LOAD document:5:"), std::string::npos) << bad.error;
  EXPECT_NE(bad.error.find("gain: -4 is out of range"), std::string::npos) << bad.error;
  EXPECT_NE(bad.error.find("unknown key 'influense' (did you mean 'influence'?)"), std::string::npos) << bad.error;
  EXPECT_NE(bad.error.find("unknown schema type 'teleport'"), std::string::npos) << bad.error;
  const ParsedBehaviours syntax = parse_behaviour_set("active: [explore\n", "doc");
  EXPECT_FALSE(syntax.ok);
  EXPECT_NE(syntax.error.find("doc:"), std::string::npos);
  EXPECT_NE(syntax.error.find("YAML syntax error"), std::string::npos);
  EXPECT_FALSE(parse_behaviour_set("", "doc").ok);
  EXPECT_FALSE(parse_behaviour_set("behaviours: {}\n", "doc").ok);  // no active behaviour named
}

TEST(BehaviourYaml, OneBehaviourNamedOrNot) {
  ParsedBehaviours p = parse_behaviour("schemas: {ahead: {type: move_ahead, gain: 7}}\n", "cautious", "doc");
  ASSERT_TRUE(p.ok) << p.error;
  ASSERT_EQ(p.behaviours.size(), 1u);
  EXPECT_EQ(p.behaviours[0].name, "cautious");
  EXPECT_EQ(p.behaviours[0].schemas[0].gain, 7.0);
  p = parse_behaviour("wander: {schemas: {n: {type: noise, params: {persistence: 20}}}}\n", "", "doc");
  ASSERT_TRUE(p.ok) << p.error;
  EXPECT_EQ(p.behaviours[0].name, "wander");
  EXPECT_EQ(p.behaviours[0].schemas[0].params.get_or("persistence", 0), 20.0);
  EXPECT_EQ(p.behaviours[0].schemas[0].gain, 10.0);  // the type's default
  EXPECT_FALSE(parse_behaviour("a: {schemas: {}}\nb: {schemas: {}}\n", "", "doc").ok);
}

ControllerConfig read(const std::string& text, std::string* errors) {
  config::Errors e;
  ControllerConfig c;
  {
    config::MapReader m(YAML::Load(text), "profile.yaml", "controller", e);
    read_controller_config(m, c);
  }
  *errors = e.to_string();
  return c;
}

TEST(ControllerConfigYaml, ReadsEveryNewSectionStrictly) {
  std::string errors;
  const ControllerConfig c = read(
      "mediator: {mode: teleoperated, idle_operator_full_autonomy: false, evaluator: {samples: 8, tolerance_m: 0.05}}\n"
      "fsm: {approach_timeout_s: 30, lost_after_s: 4}\n"
      "explore: {frontiers: false, search_cell_m: 0.5, turn_cost_m_per_rad: 0.5}\n"
      "map: {width_m: 30, height_m: 25, margin_m: 0, publish_every_ticks: 2, snapshot_period_s: 5}\n"
      "drive: {turn_hysteresis_deg: 30}\n"
      "publish: {status_every_ticks: 2, lockstep_wait_for_bridge: true, status_on_stop: false}\n"
      "perception: {camera_fov_deg: 60, max_victims: 10}\n",
      &errors);
  EXPECT_TRUE(errors.empty()) << errors;
  EXPECT_EQ(c.mediator.mode, Mode::kTeleoperated);
  EXPECT_FALSE(c.mediator.idle_operator_full_autonomy);
  EXPECT_EQ(c.mediator.evaluator.samples, 8);
  EXPECT_EQ(c.fsm.approach_timeout_s, 30.0);
  EXPECT_FALSE(c.explore.frontiers);
  EXPECT_EQ(c.map.width_m, 30.0);
  EXPECT_EQ(c.map.publish_every_ticks, 2);
  EXPECT_EQ(c.drive.turn_hysteresis_deg, 30.0);
  EXPECT_EQ(c.publish.status_every_ticks, 2);
  EXPECT_TRUE(c.publish.lockstep_wait_for_bridge);
  EXPECT_FALSE(c.publish.status_on_stop);
  EXPECT_EQ(c.perception.max_victims, 10);
}

TEST(ControllerConfigYaml, CandidatesDefaultToPerRobotAndBatchOrBothAreRead) {
  std::string errors;
  ControllerConfig c = read("{}\n", &errors);
  EXPECT_EQ(c.publish.candidates, CandidatesStream::kPerRobot);
  EXPECT_TRUE(candidates_per_robot(c.publish));
  EXPECT_FALSE(candidates_batched(c.publish));
  c = read("publish: {candidates: batch}\n", &errors);
  EXPECT_TRUE(errors.empty()) << errors;
  EXPECT_EQ(c.publish.candidates, CandidatesStream::kBatch);
  EXPECT_TRUE(candidates_batched(c.publish));
  EXPECT_FALSE(candidates_per_robot(c.publish));
  c = read("publish: {candidates: both}\n", &errors);
  EXPECT_TRUE(errors.empty()) << errors;
  EXPECT_TRUE(candidates_batched(c.publish));
  EXPECT_TRUE(candidates_per_robot(c.publish));
}

TEST(ControllerConfigYaml, AnUnknownCandidatesStreamNamesTheKeyValueAndTheAllowedOnes) {
  std::string errors;
  read("publish: {candidates: batched}\n", &errors);
  EXPECT_NE(errors.find("candidates"), std::string::npos) << errors;
  EXPECT_NE(errors.find("'batched'"), std::string::npos) << errors;
  EXPECT_NE(errors.find("per_robot, batch, both"), std::string::npos) << errors;
}

TEST(ControllerConfigYaml, RefusesBadValuesWithTheirRange) {
  std::string errors;
  read("map: {width_m: 30}\nevaluator: {}\nfsm: {approach_behaviour: nope}\nexplore: {search_cell_m: 0}\n"
       "publish: {lockstep_wait_for_bridge: 3}\n",
       &errors);
  EXPECT_NE(errors.find("give both width_m and height_m"), std::string::npos) << errors;
  EXPECT_NE(errors.find("unknown key 'evaluator'"), std::string::npos) << errors;
  EXPECT_NE(errors.find("the FSM's approach behaviour 'nope' is not defined (defined: explore, approach)"),
            std::string::npos)
      << errors;
  EXPECT_NE(errors.find("search_cell_m: 0 is out of range"), std::string::npos) << errors;
  EXPECT_NE(errors.find("lockstep_wait_for_bridge: expected true or false, got '3'"), std::string::npos) << errors;
}

TEST(ControllerConfigYaml, ProfileBehavioursReplaceTheBuiltInsByName) {
  std::string errors;
  const ControllerConfig c = read(
      "active_behaviour: cautious\n"
      "behaviours:\n"
      "  cautious: {schemas: {ahead: {type: move_ahead, gain: 10}, avoid: {type: avoid_static_obstacles, gain: 4}}}\n"
      "  explore: {schemas: {ahead: {type: move_ahead}}}\n",
      &errors);
  EXPECT_TRUE(errors.empty()) << errors;
  ASSERT_EQ(c.behaviours.size(), 2u);
  EXPECT_EQ(c.active_behaviour, "cautious");
}

}  // namespace
}  // namespace usar::controller
