#include "system/profile/profile.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include "common/config/yaml_reader.h"
#include "sim_service/config/world_yaml.h"
#include "sim_service/core/generator.h"
#include "tests/support/temp_dir.h"

namespace usar {
namespace {

namespace fs = std::filesystem;

// A temporary folder with profiles written by each test, extending the real base.
class ProfileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::copy_file(fs::path(config_dir()) / "base.yaml", dir_ / "base.yaml", fs::copy_options::overwrite_existing);
    unsetenv("USAR_DOMAIN");
  }

  std::string write(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

  // Loads and expects a ConfigError; returns its message.
  std::string refused(const std::string& path, const std::vector<std::string>& overrides = {}) {
    try {
      load_profile(path, overrides);
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    ADD_FAILURE() << "profile " << path << " was accepted";
    return {};
  }

  testing::TempDir dir_{"usar_profile_test"};
};

TEST_F(ProfileTest, EveryShippedProfileIsValid) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(config_dir())) {
    if (e.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(load_profile(e.path().string())) << e.path();
    ++n;
  }
  EXPECT_GE(n, 3);
}

TEST_F(ProfileTest, DefaultProfileRunsThreeRobotsOnATenPercentWorldInRealTime) {
  const Profile p = load_profile("default");
  EXPECT_EQ(p.robot_ids(), (std::vector<std::string>{"robot_1", "robot_2", "robot_3"}));
  EXPECT_DOUBLE_EQ(p.world.generator.obstacle_coverage, 0.10);
  EXPECT_EQ(p.sim.clock.mode, sim::ClockMode::kRealTime);
  EXPECT_DOUBLE_EQ(p.sim.clock.speed, 1.0);
  ASSERT_EQ(p.files.size(), 2u);
  EXPECT_EQ(fs::path(p.files[0]).filename(), "base.yaml");
}

// Issue 22: the thesis's system, its explore behaviour with the gains of 5.4 exactly.
TEST_F(ProfileTest, ThesisProfilesLoadTheThesissGainsExactly) {
  for (const char* name : {"thesis", "thesis_lockstep"}) {
    SCOPED_TRACE(name);
    const Profile p = load_profile(name);
    EXPECT_FALSE(p.controller.explore.frontiers);
    EXPECT_FALSE(p.world.camera_occluded_by_obstacles);
    EXPECT_EQ(p.sim.contact, sim::ContactModel::kStall);
    EXPECT_EQ(p.controller.drive.speed, controller::DriveSpeed::kMagnitude);
    EXPECT_EQ(p.controller.active_behaviour, "explore");
    const controller::BehaviourConfig* explore = nullptr;
    for (const auto& b : p.controller.behaviours)
      if (b.name == "explore") explore = &b;
    ASSERT_NE(explore, nullptr);
    std::map<std::string, const controller::SchemaConfig*> by_type;
    for (const auto& sc : explore->schemas) by_type[sc.type] = &sc;
    ASSERT_EQ(by_type.size(), 4u);
    ASSERT_EQ(explore->schemas.size(), 4u);
    EXPECT_EQ(by_type.at("noise")->gain, 10.0);
    EXPECT_EQ(by_type.at("noise")->params.get_or("persistence", -1), 100.0);
    EXPECT_EQ(by_type.at("move_ahead")->gain, 30.0);
    EXPECT_EQ(by_type.at("avoid_static_obstacles")->gain, 2.0);
    EXPECT_EQ(by_type.at("avoid_static_obstacles")->params.get_or("influence", -1), 1.28);  // 1280 mm
    EXPECT_EQ(by_type.at("avoid_static_obstacles")->params.get_or("safety_margin", -1), 1.28);  // flat: eq. 4.4 in mm
    EXPECT_EQ(by_type.at("move_to_goal")->gain, 80.0);
  }
  EXPECT_EQ(load_profile("thesis").sim.clock.mode, sim::ClockMode::kRealTime);
  EXPECT_EQ(load_profile("lockstep").sim.contact, sim::ContactModel::kBullet) << "today's system is unchanged";
  const Profile lock = load_profile("thesis_lockstep");
  EXPECT_EQ(lock.sim.clock.mode, sim::ClockMode::kLockstep);
  EXPECT_EQ(lock.qos.sensor.reliability, load_profile("lockstep").qos.sensor.reliability);
  // The studies' profiles batch the victim candidates (config/lockstep.yaml); real time keeps the
  // per-robot topic by default.
  EXPECT_EQ(lock.controller.publish.candidates, controller::CandidatesStream::kBatch);
  EXPECT_EQ(load_profile("lockstep").controller.publish.candidates, controller::CandidatesStream::kBatch);
  EXPECT_EQ(load_profile("default").controller.publish.candidates, controller::CandidatesStream::kPerRobot);
}

TEST_F(ProfileTest, TypoInAKeyIsRefusedNamingFileKeyAndAllowedKeys) {
  const auto path = write("typo.yaml", "extends: base\nworld:\n  robts: 3\n");
  const std::string e = refused(path);
  EXPECT_NE(e.find(path + ":3:3"), std::string::npos) << e;
  EXPECT_NE(e.find("world: unknown key 'robts' (did you mean 'robots'?)"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed here:"), std::string::npos) << e;
  EXPECT_NE(e.find("generator"), std::string::npos) << e;
}

TEST_F(ProfileTest, NegativeGainIsRefusedWithTheAllowedRange) {
  const auto path = write("gain.yaml",
                          "extends: base\n"
                          "controller:\n"
                          "  behaviours:\n"
                          "    explore:\n"
                          "      schemas:\n"
                          "        avoid: {type: avoid_static_obstacles, gain: -5}\n");
  const std::string e = refused(path);
  EXPECT_NE(e.find(path + ":6:"), std::string::npos) << e;
  EXPECT_NE(e.find("controller.behaviours.explore.schemas.avoid.gain: -5 is out of range (allowed: 0 .. 1000)"),
            std::string::npos)
      << e;
}

TEST_F(ProfileTest, ZeroRobotsIsRefused) {
  const auto path = write("zero.yaml", "extends: base\nworld:\n  robots: 0\n");
  const std::string e = refused(path);
  EXPECT_NE(e.find(path + ":3:3: world.robots: 0 is out of range (allowed: 1 .. 10000)"), std::string::npos) << e;
}

// The bridge's command-id window (docs/operator-api.md, "Command ids"): settings since the soak
// sizes it to its warm-up; the defaults are the bridge's former constants.
TEST_F(ProfileTest, TheCommandIdWindowIsASettingWithTheFormerDefaultsAndARange) {
  const auto defaults = load_profile(write("window.yaml", "extends: base\n"));
  EXPECT_EQ(defaults.hmi.command_ids, 20000);
  EXPECT_EQ(defaults.hmi.verdicts_per_operator, 1000);
  const auto set = load_profile(write("window60.yaml", "extends: base\nhmi: {command_ids: 60, verdicts_per_operator: 30}\n"));
  EXPECT_EQ(set.hmi.command_ids, 60);
  EXPECT_EQ(set.hmi.verdicts_per_operator, 30);
  const auto path = write("window0.yaml", "extends: base\nhmi:\n  command_ids: 0\n");
  const std::string e = refused(path);
  EXPECT_NE(e.find(path + ":3:3: hmi.command_ids: 0 is out of range (allowed: 1 .. 100000000)"), std::string::npos) << e;
}

TEST_F(ProfileTest, AllProblemsAreReportedAtOnce) {
  const auto path = write("many.yaml",
                          "extends: base\nsim:\n  clock: {mode: turbo, speed: fast, lockstep_operators: 17,"
                          " lockstep_operator_every_ticks: 0}\n  publish: {clock_every_ticks: 11}\n"
                          "dds: {domain: 500}\n");
  const std::string e = refused(path);
  EXPECT_NE(e.find("sim.publish.clock_every_ticks: 11 is out of range (allowed: 1 .. 10)"), std::string::npos) << e;
  EXPECT_NE(e.find("sim.clock.lockstep_operators: 17 is out of range (allowed: 0 .. 16)"), std::string::npos) << e;
  EXPECT_NE(e.find("sim.clock.lockstep_operator_every_ticks: 0 is out of range (allowed: 1 .. 600)"), std::string::npos) << e;
  EXPECT_NE(e.find("sim.clock.mode: 'turbo' is not allowed (allowed: real_time, lockstep)"), std::string::npos) << e;
  EXPECT_NE(e.find("sim.clock.speed: expected a number, got 'fast'"), std::string::npos) << e;
  EXPECT_NE(e.find("dds.domain: 500 is out of range (allowed: 0 .. 232)"), std::string::npos) << e;
}

TEST_F(ProfileTest, ErrorsNameTheFileThatSetTheValue) {
  write("middle.yaml", "extends: base\nsim:\n  clock: {speed: 2.0}\n");
  const auto path = write("leaf.yaml", "extends: middle\nsim:\n  laser: {beams: -1}\n");
  const std::string e = refused(path);
  EXPECT_NE(e.find(path + ":3:"), std::string::npos) << e;
  EXPECT_NE(e.find("sim.laser.beams: -1 is out of range"), std::string::npos) << e;
}

TEST_F(ProfileTest, ExtendsAppliesBaseFirstThenChild) {
  write("middle.yaml", "extends: base\nsim:\n  clock: {speed: 2.0, tick_s: 0.05}\n");
  const auto path = write("leaf.yaml", "extends: middle\nsim:\n  clock: {speed: 4.0}\n");
  const Profile p = load_profile(path);
  EXPECT_DOUBLE_EQ(p.sim.clock.speed, 4.0);
  EXPECT_DOUBLE_EQ(p.sim.clock.tick_s, 0.05);
  ASSERT_EQ(p.files.size(), 3u);
}

TEST_F(ProfileTest, ExtendsAListAppliesEachBaseOnceInOrder) {
  // Both extend base, which sets sim.clock.mode: real_time; base is applied
  // once, first, so it does not undo the first layer's lockstep.
  write("clock.yaml", "extends: base\nsim:\n  clock: {mode: lockstep, speed: 2.0}\n");
  write("robots.yaml", "extends: base\nsim:\n  clock: {speed: 3.0}\nworld:\n  generator: {robots: 5}\n");
  const auto path = write("both.yaml", "extends: [clock, robots]\n");
  const Profile p = load_profile(path);
  EXPECT_EQ(p.sim.clock.mode, sim::ClockMode::kLockstep);
  EXPECT_DOUBLE_EQ(p.sim.clock.speed, 3.0);  // the later base wins
  EXPECT_EQ(p.world.generator.robots, 5);
  ASSERT_EQ(p.files.size(), 4u);  // base, clock, robots, both
  EXPECT_EQ(fs::path(p.files[0]).filename(), "base.yaml");
  EXPECT_EQ(fs::path(p.files[3]).filename(), "both.yaml");
  EXPECT_NE(refused(write("empty.yaml", "extends: []\n")).find("the list of base profiles is empty"), std::string::npos);
  EXPECT_NE(refused(write("nested.yaml", "extends: [[base]]\n")).find("expected the name of a base profile or a list"),
            std::string::npos);
}

TEST_F(ProfileTest, ExtendsCycleAndMissingBaseAreRefused) {
  write("a.yaml", "extends: b\n");
  const auto b = write("b.yaml", "extends: a\n");
  EXPECT_NE(refused(b).find("forms a cycle"), std::string::npos);
  const auto c = write("c.yaml", "extends: nowhere\n");
  EXPECT_NE(refused(c).find("base profile 'nowhere' not found"), std::string::npos);
}

// Found by fuzz_profile_yaml: a base name longer than the file system allows made
// std::filesystem::exists throw out of the loader (std::terminate in the fuzzer).
TEST_F(ProfileTest, ABaseNameTheFileSystemCannotLookUpIsRefused) {
  const auto p = write("long.yaml", "extends: " + std::string(5000, 'b') + "\n");
  EXPECT_NE(refused(p).find("cannot be looked up (File name too long)"), std::string::npos) << refused(p);
  const auto q = write("long_list.yaml", "extends: [base, " + std::string(300, 'c') + "]\n");
  EXPECT_NE(refused(q).find("cannot be looked up"), std::string::npos) << refused(q);
}

TEST_F(ProfileTest, UnknownProfileNameListsTheKnownOnes) {
  try {
    load_profile("no_such_profile");
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("default"), std::string::npos) << e.what();
  }
}

TEST_F(ProfileTest, RobotIdsOfAWorldFileAreTheFilesRobots) {
  sim::GeneratorConfig g;
  g.robots = 2;
  sim::World w = sim::generate_world(g);
  w.robots[0].id = "scout_a";
  w.robots[1].id = "scout_b";
  const std::string world = (dir_ / "w.yaml").string();
  sim::save_world(w, world);
  const auto path = write("f.yaml", "extends: base\nworld:\n  source: file\n  file: w.yaml\n  robots: 5\n");
  EXPECT_EQ(load_profile(path).robot_ids(), (std::vector<std::string>{"scout_a", "scout_b"}));
}

TEST_F(ProfileTest, OverridesApplyLastAndAreValidatedToo) {
  const auto path = write("o.yaml", "extends: base\n");
  const Profile p = load_profile(path, {"sim.clock.mode=lockstep", "world.robots=5"});
  EXPECT_EQ(p.sim.clock.mode, sim::ClockMode::kLockstep);
  EXPECT_EQ(p.robot_ids().size(), 5u);
  const std::string e = refused(path, {"world.robots=0"});
  EXPECT_NE(e.find("override 'world.robots=0': world.robots: 0 is out of range"), std::string::npos) << e;
}

TEST_F(ProfileTest, OverridesThatBelongTogetherMayBeSeparate) {
  const auto path = write("o2.yaml", "extends: base\n");
  const Profile p = load_profile(path, {"dds.discovery.mode=server", "dds.discovery.servers=[\"10.0.0.1:11811\"]"});
  EXPECT_EQ(p.dds.discovery.mode, DiscoveryMode::kServer);
  ASSERT_EQ(p.dds.discovery.servers.size(), 1u);
  EXPECT_NE(refused(path, {"dds.discovery.mode=server"}).find("needs at least one Discovery Server"), std::string::npos);
}

TEST_F(ProfileTest, LockstepDropsPiggybackHeartbeatsAndTheRangeIsChecked) {
  const Profile rt = load_profile("default");
  EXPECT_TRUE(rt.qos.sensor.heartbeat_piggyback) << "real time keeps Fast DDS's immediate repairs";
  EXPECT_TRUE(rt.qos.state.heartbeat_piggyback);
  EXPECT_DOUBLE_EQ(rt.dds.heartbeat.period_s, 3.0);
  const Profile ls = load_profile("lockstep");
  EXPECT_FALSE(ls.qos.sensor.heartbeat_piggyback);
  EXPECT_FALSE(ls.qos.command.heartbeat_piggyback);
  EXPECT_FALSE(ls.qos.state.heartbeat_piggyback);
  EXPECT_TRUE(ls.qos.config.heartbeat_piggyback) << "rare, durable samples: a late reader starts at once";
  EXPECT_EQ(ls.qos.sensor.reliability, Reliability::kReliable) << "the role's other keys stay as set";
  EXPECT_LT(ls.dds.heartbeat.period_s, ls.sim.clock.lockstep_timeout_s) << "a lost sample is repaired before a timeout";
  const auto path = write("hb.yaml", "extends: base\n");
  const std::string e = refused(path, {"dds.heartbeat.period_s=0"});
  EXPECT_NE(e.find("dds.heartbeat.period_s: 0 is out of range"), std::string::npos) << e;
  EXPECT_NE(refused(path, {"dds.heartbeat.piggyback=false"}).find("unknown key 'piggyback'"), std::string::npos);
}

TEST_F(ProfileTest, OperatorRateLimitsHaveDefaultsAndTheirRangesAreChecked) {
  const Profile p = load_profile("default");
  EXPECT_TRUE(p.hmi.rate_limit.enabled);
  EXPECT_DOUBLE_EQ(p.hmi.rate_limit.commands_per_s, 100.0);
  EXPECT_DOUBLE_EQ(p.hmi.rate_limit.burst, 200.0);
  EXPECT_DOUBLE_EQ(p.hmi.rate_limit.refusal_report_s, 1.0);
  const auto path = write("rl.yaml", "extends: base\n");
  const Profile set = load_profile(path, {"hmi.rate_limit.commands_per_s=5", "hmi.rate_limit.enabled=false"});
  EXPECT_DOUBLE_EQ(set.hmi.rate_limit.commands_per_s, 5.0);
  EXPECT_FALSE(set.hmi.rate_limit.enabled);
  const std::string e = refused(path, {"hmi.rate_limit.burst=0"});
  EXPECT_NE(e.find("hmi.rate_limit.burst: 0 is out of range"), std::string::npos) << e;
  EXPECT_NE(refused(path, {"hmi.rate_limit.per_second=5"}).find("unknown key 'per_second'"), std::string::npos);
}

TEST_F(ProfileTest, TheLaunchersRestartPolicyIsReadAndChecked) {
  const Profile d = load_profile("default");
  EXPECT_TRUE(d.launch.restart.enabled);
  EXPECT_EQ(d.launch.restart.max_restarts, 5);
  const auto path = write("r.yaml", "extends: base\nlaunch:\n  restart: {max_restarts: 2, window_s: 60, initial_backoff_s: 0.2}\n");
  const Profile p = load_profile(path);
  EXPECT_EQ(p.launch.restart.max_restarts, 2);
  EXPECT_DOUBLE_EQ(p.launch.restart.window_s, 60.0);
  EXPECT_DOUBLE_EQ(p.launch.restart.initial_backoff_s, 0.2);
  std::string e = refused(path, {"launch.restart.max_restarts=-1"});
  EXPECT_NE(e.find("launch.restart.max_restarts: -1 is out of range (allowed: 0 .. 1000)"), std::string::npos) << e;
  e = refused(path, {"launch.restart.max_backoff_s=0.1"});
  EXPECT_NE(e.find("launch.restart.max_backoff_s"), std::string::npos) << e;
  EXPECT_NE(e.find("must be at least initial_backoff_s (0.2 s)"), std::string::npos) << e;
  EXPECT_NE(refused(path, {"launch.restart.budget=3"}).find("unknown key 'budget'"), std::string::npos);
}

TEST_F(ProfileTest, DomainEnvironmentOverridesTheProfile) {
  const auto path = write("d.yaml", "extends: base\n");
  setenv("USAR_DOMAIN", "42", 1);
  EXPECT_EQ(load_profile(path).dds.domain, 42);
  setenv("USAR_DOMAIN", "999", 1);
  EXPECT_NE(refused(path).find("USAR_DOMAIN"), std::string::npos);
  unsetenv("USAR_DOMAIN");
}

TEST_F(ProfileTest, RecognisersCanBeAddedUnderANewNameOrDisabled) {
  const auto path = write("r.yaml",
                          "extends: base\n"
                          "intervention:\n"
                          "  recognisers:\n"
                          "    stuck_strict: {type: stuck, params: {tolerance_m: 0.005, lookback_cycles: 8}}\n"
                          "    confused: {enabled: false}\n");
  const Profile p = load_profile(path);
  int stuck = 0;
  for (const auto& r : p.intervention.recognisers) {
    if (r.type == "stuck") ++stuck;
    if (r.name == "stuck_strict") {
      EXPECT_DOUBLE_EQ(r.params.get_or("tolerance_m", 0), 0.005);
      EXPECT_DOUBLE_EQ(r.params.get_or("lookback_cycles", 0), 8);
      EXPECT_DOUBLE_EQ(r.params.get_or("min_speed", -1), 0.02) << "unnamed parameters keep their defaults";
    }
    if (r.name == "confused") {
      EXPECT_FALSE(r.enabled);
    }
  }
  EXPECT_EQ(stuck, 2);
}

TEST_F(ProfileTest, RecogniserParametersAreCheckedAgainstTheirSpecs) {
  const auto path = write("rp.yaml",
                          "extends: base\n"
                          "intervention:\n"
                          "  recognisers:\n"
                          "    stuck: {params: {tolerance_m: -1, lookbak_cycles: 3}}\n"
                          "    mystery: {type: clairvoyance}\n");
  const std::string e = refused(path);
  EXPECT_NE(e.find("intervention.recognisers.stuck.params.tolerance_m: -1 is out of range"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'lookbak_cycles' (did you mean 'lookback_cycles'?)"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown recogniser type 'clairvoyance'"), std::string::npos) << e;
}

TEST_F(ProfileTest, BehavioursAreCheckedAgainstSchemaTypes) {
  const auto path = write("b.yaml",
                          "extends: base\n"
                          "controller:\n"
                          "  active_behaviour: wander\n"
                          "  behaviours:\n"
                          "    explore:\n"
                          "      schemas:\n"
                          "        jump: {type: teleport}\n");
  const std::string e = refused(path);
  EXPECT_NE(e.find("unknown schema type 'teleport'"), std::string::npos) << e;
  EXPECT_NE(e.find("behaviour 'wander' is not defined (defined: explore, approach)"), std::string::npos) << e;
}

TEST_F(ProfileTest, WorldFileMustExist) {
  const auto path = write("w.yaml", "extends: base\nworld: {source: file, file: worlds/none.yaml}\n");
  const std::string e = refused(path);
  EXPECT_NE(e.find("world.file: world file '"), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
}

}  // namespace
}  // namespace usar
