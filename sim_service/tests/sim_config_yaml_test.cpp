// The profile's sim section: options are read strictly, bad values are refused
// naming the file, the key, the value and what is allowed.
#include <gtest/gtest.h>

#include "common/config/yaml_reader.h"
#include "sim_service/config/sim_config_yaml.h"

namespace usar::sim {
namespace {

/// Reads `yaml` as the sim section of `file`; the problems found.
std::vector<config::Problem> read(const std::string& yaml, SimConfig& out, const std::string& file = "profile.yaml") {
  config::Errors errors;
  {
    config::MapReader m(YAML::Load(yaml), file, "sim", errors);
    read_sim_config(m, out);
  }
  return errors.problems();
}

TEST(SimConfigYaml, ContactDefaultsToBulletAndReadsStall) {
  SimConfig cfg;
  EXPECT_EQ(cfg.contact, ContactModel::kBullet);
  EXPECT_TRUE(read("rays: grid\n", cfg).empty());
  EXPECT_EQ(cfg.contact, ContactModel::kBullet);
  EXPECT_TRUE(read("contact: stall\n", cfg).empty());
  EXPECT_EQ(cfg.contact, ContactModel::kStall);
  EXPECT_TRUE(read("contact: bullet\n", cfg).empty());
  EXPECT_EQ(cfg.contact, ContactModel::kBullet);
}

TEST(SimConfigYaml, AnUnknownContactModelNamesFileKeyValueAndTheAllowedOnes) {
  SimConfig cfg;
  const auto problems = read("contact: slide\n", cfg, "my_profile.yaml");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].file, "my_profile.yaml");
  EXPECT_EQ(problems[0].line, 1);
  EXPECT_EQ(problems[0].key, "sim.contact");
  EXPECT_NE(problems[0].message.find("'slide'"), std::string::npos) << problems[0].message;
  EXPECT_NE(problems[0].message.find("bullet, stall"), std::string::npos) << problems[0].message;
  EXPECT_EQ(cfg.contact, ContactModel::kBullet) << "a refused value leaves the default";
}

// The lockstep's wedged bound (a live peer silent this long fails the run) must exceed the
// timeout for a gone one; the control: a longer one is read.
TEST(SimConfigYaml, TheLockstepWedgedBoundMustBeLongerThanTheTimeout) {
  SimConfig cfg;
  EXPECT_DOUBLE_EQ(cfg.clock.lockstep_wedged_s, 120.0);
  EXPECT_TRUE(read("clock: {lockstep_timeout_s: 2.0, lockstep_wedged_s: 30.0}\n", cfg).empty());
  EXPECT_DOUBLE_EQ(cfg.clock.lockstep_wedged_s, 30.0);
  const auto problems = read("clock: {lockstep_timeout_s: 5.0, lockstep_wedged_s: 5.0}\n", cfg, "my_profile.yaml");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].file, "my_profile.yaml");
  EXPECT_EQ(problems[0].key, "sim.clock.lockstep_wedged_s");
  EXPECT_NE(problems[0].message.find("longer than lockstep_timeout_s (5 s)"), std::string::npos) << problems[0].message;
}

TEST(SimConfigYaml, RobotStatesDefaultToPerRobotAndLockstepAlwaysUsesThePerRobotTopic) {
  SimConfig cfg;
  EXPECT_EQ(cfg.publish.robot_states, RobotStatesStream::kPerRobot);
  EXPECT_TRUE(states_per_robot(cfg));
  EXPECT_FALSE(states_batched(cfg));
  EXPECT_TRUE(read("publish: {robot_states: batch}\n", cfg).empty());
  EXPECT_EQ(cfg.publish.robot_states, RobotStatesStream::kBatch);
  EXPECT_TRUE(states_batched(cfg));
  EXPECT_FALSE(states_per_robot(cfg));
  EXPECT_TRUE(read("publish: {robot_states: both}\n", cfg).empty());
  EXPECT_TRUE(states_batched(cfg));
  EXPECT_TRUE(states_per_robot(cfg));
  cfg.clock.mode = ClockMode::kLockstep;  // lockstep readers take the states per robot in tick order
  EXPECT_EQ(robot_states_stream(cfg), RobotStatesStream::kPerRobot);
  EXPECT_FALSE(states_batched(cfg));
}

TEST(SimConfigYaml, AnUnknownRobotStatesStreamNamesTheKeyValueAndTheAllowedOnes) {
  SimConfig cfg;
  const auto problems = read("publish:\n  robot_states: batched\n", cfg, "my_profile.yaml");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].key, "sim.publish.robot_states");
  EXPECT_NE(problems[0].message.find("'batched'"), std::string::npos) << problems[0].message;
  EXPECT_NE(problems[0].message.find("per_robot, batch, both"), std::string::npos) << problems[0].message;
}

TEST(SimConfigYaml, AMisspeltContactKeyIsRefused) {
  SimConfig cfg;
  const auto problems = read("contacts: stall\n", cfg);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].message.find("did you mean 'contact'"), std::string::npos) << problems[0].message;
}

}  // namespace
}  // namespace usar::sim
