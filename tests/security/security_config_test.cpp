// The secure profile's configuration (docs/configuration.md, `dds.security.*`): strict keys,
// paths relative to the profile file, and the launcher's one identity per process.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "common/config/yaml_reader.h"
#include "common/dds/participant.h"
#include "launcher/process_plan.h"
#include "system/profile/profile.h"
#include "tests/support/temp_dir.h"

namespace usar {
namespace {

namespace fs = std::filesystem;

std::string refused(const std::string& profile, const std::vector<std::string>& overrides) {
  try {
    load_profile(profile, overrides);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << profile << " was accepted";
  return {};
}

// The value of `--set dds.security.identity=...` in a process's arguments, or "".
std::string identity_of(const launch::ProcessSpec& s) {
  const std::string key = "dds.security.identity=";
  for (const auto& a : s.args)
    if (a.rfind(key, 0) == 0) return a.substr(key.size());
  return {};
}

TEST(SecurityConfig, TheSecureProfileNamesTheRepositorysSecurityDirectory) {
  unsetenv("USAR_DOMAIN");
  const Profile p = load_profile("secure");
  EXPECT_TRUE(p.dds.security.enabled());
  EXPECT_EQ(fs::path(p.dds.security.dir), (fs::path(config_dir()) / ".." / "security").lexically_normal());
  EXPECT_EQ(p.dds.transport, Transport::kUdp);
  // Control: the default profile has no security.
  EXPECT_FALSE(load_profile("default").dds.security.enabled());
}

TEST(SecurityConfig, BadIdentityNamesAndSharedMemoryAreRefusedNamingKeyAndAllowed) {
  unsetenv("USAR_DOMAIN");
  const std::string bad = refused("secure", {"dds.security.identity=../ca"});
  EXPECT_NE(bad.find("dds.security.identity: '../ca' is not an identity name (allowed: letters, digits"),
            std::string::npos) << bad;
  const std::string shm = refused("secure", {"dds.transport=shm"});
  EXPECT_NE(shm.find("dds.transport: 'shm' with dds.security.dir set"), std::string::npos) << shm;
  EXPECT_NE(shm.find("allowed: udp"), std::string::npos) << shm;
  const std::string typo = refused("secure", {"dds.security.identty=sim"});
  EXPECT_NE(typo.find("unknown key 'identty'"), std::string::npos) << typo;
  const std::string domain = refused("secure", {"dds.domain=231"});
  EXPECT_NE(domain.find("dds.domain: 231 with dds.security.dir set: the governance covers domains 0 .. 230"),
            std::string::npos) << domain;
  // Control: the same keys with allowed values load.
  EXPECT_NO_THROW(load_profile("secure", {"dds.security.identity=controller_2", "dds.transport=udp", "dds.domain=230"}));
}

TEST(SecurityConfig, AParticipantWithoutIdentityOrMaterialIsRefusedNamingWhatIsMissing) {
  SecurityConfig sec;
  EXPECT_TRUE(dds::security_properties(sec).empty()) << "security off: no properties";
  testing::TempDir dir("usar_secconfig");
  sec.dir = dir.path().string();
  try {
    dds::security_properties(sec);
    ADD_FAILURE() << "no identity was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("dds.security.identity is empty"), std::string::npos) << e.what();
  }
  sec.identity = "sim";
  try {
    dds::security_properties(sec);
    ADD_FAILURE() << "an empty directory was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ca.pem is missing"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("./usar security init"), std::string::npos) << e.what();
  }
}

TEST(SecurityConfig, TheLauncherGivesEachProcessItsOwnIdentityOnlyWhenSecure) {
  unsetenv("USAR_DOMAIN");
  const Profile secure = load_profile("secure", {"controller.robots_per_process=2"});
  std::vector<std::string> ids;
  for (const auto& s : launch::plan_processes(secure, "secure.yaml", {})) ids.push_back(identity_of(s));
  EXPECT_EQ(ids, (std::vector<std::string>{"sim", "controller_1", "controller_2", "intervention", "bridge"}));
  // Control: without security the arguments carry no identity (the plain launch is unchanged).
  for (const auto& s : launch::plan_processes(load_profile("default"), "default.yaml", {}))
    EXPECT_EQ(identity_of(s), "") << s.name;
}

// The value after `--set KEY=` in a plan's arguments, or "" if it has none.
std::string setting_of(const launch::ProcessSpec& s, const std::string& key) {
  for (std::size_t i = 0; i + 1 < s.args.size(); ++i)
    if (s.args[i] == "--set" && s.args[i + 1].rfind(key + "=", 0) == 0) return s.args[i + 1].substr(key.size() + 1);
  return "";
}

TEST(SecurityConfig, TheLauncherTellsEverySecureServiceToRestartOnAStalledHandshake) {
  unsetenv("USAR_DOMAIN");
  for (const auto& s : launch::plan_processes(load_profile("secure"), "secure.yaml", {}))
    EXPECT_EQ(setting_of(s, "dds.security.handshake_timeout_s"), "15") << s.name;
  for (const auto& s : launch::plan_processes(load_profile("secure", {"launch.restart.handshake_timeout_s=7.5"}),
                                              "secure.yaml", {}))
    EXPECT_EQ(setting_of(s, "dds.security.handshake_timeout_s"), "7.5") << s.name;
  // Controls: off when the launcher restarts nothing, when set to 0, and without security; a
  // service started by hand keeps the key's default, off.
  for (const auto& s : launch::plan_processes(load_profile("secure", {"launch.restart.enabled=false"}), "secure.yaml", {}))
    EXPECT_EQ(setting_of(s, "dds.security.handshake_timeout_s"), "") << s.name;
  for (const auto& s : launch::plan_processes(load_profile("secure", {"launch.restart.handshake_timeout_s=0"}),
                                              "secure.yaml", {}))
    EXPECT_EQ(setting_of(s, "dds.security.handshake_timeout_s"), "") << s.name;
  for (const auto& s : launch::plan_processes(load_profile("default"), "default.yaml", {}))
    EXPECT_EQ(setting_of(s, "dds.security.handshake_timeout_s"), "") << s.name;
  EXPECT_DOUBLE_EQ(load_profile("secure").dds.security.handshake_timeout_s, 0.0);
  EXPECT_DOUBLE_EQ(load_profile("secure", {"dds.security.handshake_timeout_s=15"}).dds.security.handshake_timeout_s, 15.0);
  try {
    load_profile("secure", {"dds.security.handshake_timeout_s=-1"});
    ADD_FAILURE() << "a negative timeout was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("handshake_timeout_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace usar
