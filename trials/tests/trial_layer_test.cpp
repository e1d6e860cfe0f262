// The per-trial profile layer (trial.yaml) loads into the same Profile as the
// "--set" overrides the runner passed before it, for each control system.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/config/yaml_reader.h"
#include "system/profile/profile.h"
#include "trials/config/trials_yaml.h"
#include "trials/core/trial_layer.h"

namespace {

namespace fs = std::filesystem;
using usar::Profile;
using usar::trials::ControlSystem;

// The overrides usar_trials built as strings before the layer (the reference).
std::vector<std::string> old_overrides(const usar::trials::TrialSpec& t, int domain, int operator_every_ticks) {
  auto fmt = [](double v) {
    std::ostringstream o;
    o.precision(17);
    o << v;
    return o.str();
  };
  const char* mode = t.system == ControlSystem::kAutonomous     ? "autonomous"
                     : t.system == ControlSystem::kTeleoperated ? "teleoperated"
                                                                : "weighted";
  return {"dds.domain=" + std::to_string(domain),
          "world.source=file",
          "world.file=" + fs::absolute(t.world_file).string(),
          "world.generator.robots=" + std::to_string(t.robots),
          "sim.laser.noise_sd_m=" + fmt(t.laser_noise_sd_m),
          "sim.noise_seed=" + std::to_string(t.seed),
          "controller.mediator.mode=" + std::string(mode),
          "controller.robots_per_process=" + std::to_string(t.robots),
          "hmi.foxglove.enabled=false",
          "hmi.http.enabled=false",
          "hmi.status_print_period_s=0",
          "intervention.journal_sync=false",
          "qos.state.history=100",
          "sim.clock.lockstep_truth_readers=1",
          "controller.publish.status_every_ticks=" + std::to_string(operator_every_ticks),
          "controller.publish.candidates_every_ticks=2",
          "controller.publish.lockstep_wait_for_bridge=true",
          "sim.publish.clock_every_ticks=5",
          "sim.publish.state_every_ticks=5",
          "sim.publish.state_on_change=false",
          "controller.publish.status_on_stop=false",
          "dds.transport=udp+shm",
          "sim.clock.lockstep_operators=" + std::string(t.system == ControlSystem::kAutonomous ? "0" : "1"),
          "sim.clock.lockstep_operator_every_ticks=" + std::to_string(operator_every_ticks)};
}

// Every field the overrides set, and the profile's one-paragraph summary.
void expect_same(const Profile& a, const Profile& b) {
  EXPECT_EQ(a.dds.domain, b.dds.domain);
  EXPECT_EQ(a.dds.transport, b.dds.transport);
  EXPECT_EQ(a.world.source, b.world.source);
  EXPECT_EQ(a.world.file, b.world.file);
  EXPECT_EQ(a.world.generator.robots, b.world.generator.robots);
  EXPECT_EQ(a.sim.laser.noise_sd_m, b.sim.laser.noise_sd_m);
  EXPECT_EQ(a.sim.noise_seed, b.sim.noise_seed);
  EXPECT_EQ(a.controller.mediator.mode, b.controller.mediator.mode);
  EXPECT_EQ(a.controller.robots_per_process, b.controller.robots_per_process);
  EXPECT_EQ(a.hmi.foxglove.enabled, b.hmi.foxglove.enabled);
  EXPECT_EQ(a.hmi.http.enabled, b.hmi.http.enabled);
  EXPECT_EQ(a.hmi.status_print_period_s, b.hmi.status_print_period_s);
  EXPECT_EQ(a.intervention.journal_sync, b.intervention.journal_sync);
  EXPECT_EQ(a.qos.state.history_depth, b.qos.state.history_depth);
  EXPECT_EQ(a.sim.clock.lockstep_truth_readers, b.sim.clock.lockstep_truth_readers);
  EXPECT_EQ(a.sim.clock.lockstep_operators, b.sim.clock.lockstep_operators);
  EXPECT_EQ(a.sim.clock.lockstep_operator_every_ticks, b.sim.clock.lockstep_operator_every_ticks);
  EXPECT_EQ(a.sim.clock.tick_s, b.sim.clock.tick_s);
  EXPECT_EQ(a.sim.publish.clock_every_ticks, b.sim.publish.clock_every_ticks);
  EXPECT_EQ(a.sim.publish.state_every_ticks, b.sim.publish.state_every_ticks);
  EXPECT_EQ(a.sim.publish.state_on_change, b.sim.publish.state_on_change);
  EXPECT_EQ(a.controller.publish.status_every_ticks, b.controller.publish.status_every_ticks);
  EXPECT_EQ(a.controller.publish.candidates_every_ticks, b.controller.publish.candidates_every_ticks);
  EXPECT_EQ(a.controller.publish.lockstep_wait_for_bridge, b.controller.publish.lockstep_wait_for_bridge);
  EXPECT_EQ(a.controller.publish.status_on_stop, b.controller.publish.status_on_stop);
  EXPECT_EQ(a.robot_ids(), b.robot_ids());
  // The summary names the profile; the layer is "trial", the old one the study's profile.
  std::string sa = usar::summary(a), sb = usar::summary(b);
  sa.replace(sa.find("'" + a.name + "'"), a.name.size() + 2, "''");
  sb.replace(sb.find("'" + b.name + "'"), b.name.size() + 2, "''");
  EXPECT_EQ(sa, sb);
  // The layer applies the same files under it, then itself.
  ASSERT_EQ(a.files.size(), b.files.size() + 1);
  for (std::size_t i = 0; i < b.files.size(); ++i)
    EXPECT_EQ(fs::weakly_canonical(a.files[i]), fs::weakly_canonical(b.files[i]));
}

TEST(TrialLayer, LoadsIntoTheProfileTheOverridesGave) {
  const fs::path dir = fs::temp_directory_path() / ("trial_layer_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (ControlSystem system : {ControlSystem::kAutonomous, ControlSystem::kTeleoperated, ControlSystem::kBlending}) {
    usar::trials::TrialSpec t;
    t.world_file = USAR_TEST_WORLD_FILE;
    t.system = system;
    t.robots = 3;
    t.seed = 7;
    t.laser_noise_sd_m = 0.05;
    const int domain = 17, every = 5;
    const std::string file = (dir / "trial.yaml").string();
    usar::trials::write_trial_layer(usar::trials::trial_layer(t, domain, every),
                                    fs::absolute(usar::resolve_profile_path("lockstep")).string(), file);
    SCOPED_TRACE(usar::trials::mediator_mode(system));
    expect_same(usar::load_profile(file), usar::load_profile("lockstep", old_overrides(t, domain, every)));
  }
  fs::remove_all(dir);
}

// Secure trials: the same profile but for DDS Security on over UDP only (the secure profile's
// transport; the profile refuses shared memory with security on).
TEST(TrialLayer, ASecureLayerDiffersOnlyInSecurityAndTransport) {
  const fs::path dir = fs::temp_directory_path() / ("trial_layer_secure_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  usar::trials::TrialSpec t;
  t.world_file = USAR_TEST_WORLD_FILE;
  t.system = ControlSystem::kBlending;
  const std::string plain = (dir / "plain.yaml").string(), secure = (dir / "secure.yaml").string();
  const std::string base = fs::absolute(usar::resolve_profile_path("lockstep")).string();
  usar::trials::write_trial_layer(usar::trials::trial_layer(t, 17, 5), base, plain);
  usar::trials::write_trial_layer(usar::trials::trial_layer(t, 17, 5, (dir / "kit").string()), base, secure);
  Profile a = usar::load_profile(secure);
  const Profile b = usar::load_profile(plain);
  EXPECT_TRUE(a.dds.security.enabled());
  EXPECT_EQ(a.dds.security.dir, (dir / "kit").string());
  EXPECT_EQ(a.dds.transport, usar::Transport::kUdp);
  EXPECT_FALSE(b.dds.security.enabled());
  EXPECT_EQ(b.dds.transport, usar::Transport::kUdpShm);
  // The rest is the plain trial's: with those two put back, the same one-paragraph summary.
  a.dds.transport = b.dds.transport;
  a.dds.security = b.dds.security;
  std::string sa = usar::summary(a), sb = usar::summary(b);
  sa.replace(sa.find("'" + a.name + "'"), a.name.size() + 2, "''");
  sb.replace(sb.find("'" + b.name + "'"), b.name.size() + 2, "''");
  EXPECT_EQ(sa, sb);
  EXPECT_EQ(a.robot_ids(), b.robot_ids());
  EXPECT_EQ(a.controller.mediator.mode, b.controller.mediator.mode);
  EXPECT_EQ(a.sim.clock.lockstep_operators, b.sim.clock.lockstep_operators);
  fs::remove_all(dir);
}

TEST(TrialLayer, ValidatesStrictly) {
  const fs::path dir = fs::temp_directory_path() / ("trial_layer_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  usar::trials::TrialLayer l;
  l.world_file = USAR_TEST_WORLD_FILE;
  l.operator_every_ticks = 0;  // out of range for the controller's and the sim's periods
  const std::string file = (dir / "trial.yaml").string();
  usar::trials::write_trial_layer(l, fs::absolute(usar::resolve_profile_path("lockstep")).string(), file);
  EXPECT_THROW(usar::load_profile(file), usar::config::ConfigError);
  fs::remove_all(dir);
}

TEST(OperatorStats, RoundTripsAndRejectsUnknownKeys) {
  const fs::path file = fs::temp_directory_path() / ("operator_stats_" + std::to_string(::getpid()) + ".yaml");
  usar::trials::OperatorStats s;
  s.commands = 42;
  s.accepted = 40;
  s.rejected = 2;
  s.incomplete_views = 1;
  s.unanswered = 3;
  s.activity.load = {7, 4, 2, 1, 3.5, 9.25, 48.5, 600.0};
  usar::trials::write_operator_stats(s, file.string());
  const auto r = usar::trials::load_operator_stats(file.string());
  EXPECT_EQ(r.commands, 42u);
  EXPECT_EQ(r.accepted, 40u);
  EXPECT_EQ(r.rejected, 2u);
  EXPECT_EQ(r.incomplete_views, 1u);
  EXPECT_EQ(r.unanswered, 3u);
  EXPECT_EQ(r.activity.load.help_alerts, 7u);
  EXPECT_EQ(r.activity.load.answered, 4u);
  EXPECT_EQ(r.activity.load.cleared_first, 2u);
  EXPECT_EQ(r.activity.load.open_at_end, 1u);
  EXPECT_DOUBLE_EQ(r.activity.load.wait_median_s, 3.5);
  EXPECT_DOUBLE_EQ(r.activity.load.wait_p90_s, 9.25);
  EXPECT_DOUBLE_EQ(r.activity.load.neglect_mean_s, 48.5);
  EXPECT_DOUBLE_EQ(r.activity.load.neglect_max_s, 600.0);
  {
    std::ofstream o(file, std::ios::app);
    o << "sent: 1\n";
  }
  EXPECT_THROW(usar::trials::load_operator_stats(file.string()), usar::config::ConfigError);
  fs::remove(file);
}

}  // namespace
