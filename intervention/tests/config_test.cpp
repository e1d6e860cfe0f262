// The profile's intervention section: keys, recognisers added, tuned and disabled by name, strictness.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "common/config/yaml_reader.h"
#include "system/profile/profile.h"
#include "tests/support/temp_dir.h"

namespace usar {
namespace {

namespace fs = std::filesystem;

class InterventionConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::copy_file(fs::path(config_dir()) / "base.yaml", dir_ / "base.yaml", fs::copy_options::overwrite_existing);
    unsetenv("USAR_DOMAIN");
  }
  std::string write(const std::string& text) {
    const auto p = dir_ / "p.yaml";
    std::ofstream(p) << "extends: base\n" << text;
    return p.string();
  }
  std::string refused(const std::string& path) {
    try {
      load_profile(path);
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    ADD_FAILURE() << "the profile was accepted";
    return {};
  }
  const intervention::RecogniserConfig* find(const Profile& p, const std::string& name) {
    for (const auto& r : p.intervention.recognisers)
      if (r.name == name) return &r;
    return nullptr;
  }
  testing::TempDir dir_{"usar_intervention_config_test"};
};

TEST_F(InterventionConfigTest, DefaultsGiveOneRecogniserOfEachTypeAndTheJournal) {
  const Profile p = load_profile(write(""));
  EXPECT_EQ(p.intervention.memory_cycles, 5);
  EXPECT_EQ(p.intervention.journal_path, "run/alerts.journal");
  EXPECT_TRUE(p.intervention.journal_sync);
  EXPECT_EQ(p.intervention.resolved_history, 200);
  for (const char* t : {"stuck", "confused", "victim_spotted", "controller_offline", "safe_stop", "operator_neglect"}) {
    ASSERT_NE(find(p, t), nullptr) << t;
    EXPECT_TRUE(find(p, t)->enabled);
  }
  EXPECT_EQ(find(p, "stuck")->raise_after_cycles, 3);
  EXPECT_DOUBLE_EQ(find(p, "stuck")->params.get_or("tolerance_m", -1), 0.01);
}

TEST_F(InterventionConfigTest, AProfileAddsTunesAndDisablesRecognisersByName) {
  const Profile p = load_profile(write(
      "intervention:\n"
      "  memory_cycles: 8\n"
      "  journal_path: /tmp/x/alerts.journal\n"
      "  journal_sync: false\n"
      "  resolved_history: 5\n"
      "  recognisers:\n"
      "    stuck_patient: {type: stuck, severity: critical, raise_after_cycles: 15, clear_after_cycles: 30,\n"
      "                    params: {tolerance_m: 0.02, max_lookback_cycles: 40}}\n"
      "    stuck: {params: {min_speed: 0.05}}\n"
      "    confused: {enabled: false}\n"
      "    operator_neglect: {params: {neglect_s: 12}}\n"));
  EXPECT_EQ(p.intervention.memory_cycles, 8);
  EXPECT_EQ(p.intervention.journal_path, "/tmp/x/alerts.journal");
  EXPECT_FALSE(p.intervention.journal_sync);
  EXPECT_EQ(p.intervention.resolved_history, 5);
  const auto* patient = find(p, "stuck_patient");
  ASSERT_NE(patient, nullptr);
  EXPECT_EQ(patient->type, "stuck");
  EXPECT_EQ(patient->severity, intervention::Severity::kCritical);
  EXPECT_EQ(patient->raise_after_cycles, 15);
  EXPECT_EQ(patient->clear_after_cycles, 30);
  EXPECT_DOUBLE_EQ(patient->params.get_or("tolerance_m", -1), 0.02);
  EXPECT_DOUBLE_EQ(patient->params.get_or("lookback_cycles", -1), 4) << "unnamed parameters keep their defaults";
  EXPECT_DOUBLE_EQ(find(p, "stuck")->params.get_or("min_speed", -1), 0.05);
  EXPECT_EQ(find(p, "stuck")->raise_after_cycles, 3) << "tuning one parameter keeps the rest";
  EXPECT_FALSE(find(p, "confused")->enabled);
  EXPECT_DOUBLE_EQ(find(p, "operator_neglect")->params.get_or("neglect_s", -1), 12);
}

TEST_F(InterventionConfigTest, MistakesAreNamedWithWhatIsAllowed) {
  const std::string e = refused(write(
      "intervention:\n"
      "  offline_lease_s: 1.0\n"
      "  resolved_history: -1\n"
      "  recognisers:\n"
      "    stuck: {severity: urgent, raise_after_cycles: 0}\n"
      "    newcomer: {params: {x: 1}}\n"
      "    victim_spotted: {params: {max_range_m: 1000}}\n"));
  EXPECT_NE(e.find("intervention: unknown key 'offline_lease_s'"), std::string::npos) << e;
  EXPECT_NE(e.find("resolved_history"), std::string::npos) << e;
  EXPECT_NE(e.find("'urgent' is not allowed (allowed: info, warning, critical)"), std::string::npos) << e;
  EXPECT_NE(e.find("raise_after_cycles"), std::string::npos) << e;
  EXPECT_NE(e.find("a new recogniser needs a type"), std::string::npos) << e;
  EXPECT_NE(e.find("max_range_m: 1000 is out of range"), std::string::npos) << e;
}

TEST_F(InterventionConfigTest, TheHoldOffIsPerTypeAndTunableAndTheCompactionThresholdIsChecked) {
  const Profile d = load_profile(write(""));
  EXPECT_EQ(find(d, "victim_spotted")->hold_off_s, 60.0);
  EXPECT_EQ(find(d, "controller_offline")->hold_off_s, 0.0) << "a lost controller is always news";
  EXPECT_EQ(d.intervention.journal_compact_kib, 1024);
  EXPECT_EQ(d.hmi.journal_path, "run/bridge.journal");
  EXPECT_EQ(d.hmi.journal_compact_kib, 4096);
  const Profile p = load_profile(write(
      "intervention:\n"
      "  journal_compact_kib: 64\n"
      "  recognisers:\n"
      "    stuck: {hold_off_s: 15}\n"
      "hmi: {journal_path: /tmp/b.journal, journal_sync: false, journal_compact_kib: 8}\n"));
  EXPECT_EQ(find(p, "stuck")->hold_off_s, 15.0);
  EXPECT_EQ(p.intervention.journal_compact_kib, 64);
  EXPECT_EQ(p.hmi.journal_path, "/tmp/b.journal");
  EXPECT_FALSE(p.hmi.journal_sync);
  EXPECT_EQ(p.hmi.journal_compact_kib, 8);
  const std::string e = refused(write(
      "intervention:\n"
      "  journal_compact_kib: 1\n"
      "  recognisers:\n"
      "    victim_spotted: {hold_off_s: -5}\n"
      "hmi: {journal_compact_kib: 0}\n"));
  EXPECT_NE(e.find("journal_compact_kib"), std::string::npos) << e;
  EXPECT_NE(e.find("hold_off_s"), std::string::npos) << e;
  EXPECT_NE(e.find("-5"), std::string::npos) << e;
}

}  // namespace
}  // namespace usar
