// The secure profile's configuration (docs/configuration.md, `dds.security.*`): strict keys,
// paths relative to the profile file, the launcher's one identity per process; and the material
// (system/security/usar-security): `init` on material made by an older version.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string_view>

#include "common/config/yaml_reader.h"
#include "common/dds/participant.h"
#include "common/process/child_process.h"
#include "launcher/process_plan.h"
#include "system/profile/profile.h"
#include "tests/support/process.h"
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

// The launcher's bound per stalled peer: every service it restarts for a stall but the sim
// (which only logs one) reports the peer in a file of its own; a list of peers to ignore loads.
TEST(SecurityConfig, EveryRestartedSecureServiceButTheSimReportsItsStalledPeer) {
  unsetenv("USAR_DOMAIN");
  for (const auto& s : launch::plan_processes(load_profile("secure"), "secure.yaml", {})) {
    const std::string expected = s.name == "sim" ? "" : "run/" + s.name + ".handshake_stall";
    EXPECT_EQ(setting_of(s, "dds.security.handshake_report"), expected) << s.name;
    EXPECT_EQ(s.handshake_report, expected) << s.name;
  }
  // Controls: none without stall restarts, none without security.
  for (const auto& s : launch::plan_processes(load_profile("secure", {"launch.restart.handshake_timeout_s=0"}),
                                              "secure.yaml", {}))
    EXPECT_EQ(setting_of(s, "dds.security.handshake_report"), "") << s.name;
  for (const auto& s : launch::plan_processes(load_profile("default"), "default.yaml", {}))
    EXPECT_EQ(setting_of(s, "dds.security.handshake_report"), "") << s.name;
  // ... and none where no launcher reads them (the compose stack), the stall restarts kept.
  for (const auto& s : launch::plan_processes(load_profile("secure"), "secure.yaml", {}, launch::HandshakeReports::kNone)) {
    EXPECT_EQ(setting_of(s, "dds.security.handshake_report"), "") << s.name;
    EXPECT_EQ(s.handshake_report, "") << s.name;
    EXPECT_EQ(setting_of(s, "dds.security.handshake_timeout_s"), "15") << s.name;
  }
  const auto ignore = load_profile("secure", {"dds.security.handshake_ignore=[db.1a.a9, 9d.92.95]"}).dds.security.handshake_ignore;
  EXPECT_EQ(ignore, (std::vector<std::string>{"db.1a.a9", "9d.92.95"}));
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

// usar-security (docs/security.md, "Material"): what `cmd` prints on stdout, and its exit code.
struct Outcome {
  int code = -1;
  std::string out;
};

Outcome shell(const std::string& cmd) {
  Outcome r;
  process::ChildOptions o;
  o.argv = {"sh", "-c", cmd + " 2>/dev/null"};
  o.output = process::OutputMode::kLines;
  o.on_line = [&](std::string_view line) { r.out.append(line).append("\n"); };
  process::ChildProcess child(o);
  const std::optional<process::ExitStatus> status = child.wait(std::chrono::minutes(2));
  r.code = status ? status->shell_code() : -1;
  return r;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Material made by an older usar-security lacks the grants added since (the candidates batch,
// the sim's states batch): `init` on it brings the signed permissions up to date, keeps the keys
// and certificates and the revocations, says so, and leaves up-to-date documents as they are.
TEST(SecurityMaterial, InitOnOldMaterialRestoresTheNewGrantsKeepsKeysAndRevocationsAndSaysSo) {
  testing::TempDir dir("usar_secmaterial");
  const std::string script = testing::source_dir() + "/system/security/usar-security";
  const std::string d = dir.path().string();
  const std::string init = script + " init --dir " + d + " --controllers 2 --operators bob";
  const Outcome made = shell(init);
  ASSERT_EQ(made.code, 0) << made.out;
  EXPECT_TRUE(has(made.out, "permissions.p7s made")) << made.out;
  ASSERT_EQ(shell(script + " revoke operator_bob --dir " + d).code, 0);
  const std::string cert = slurp(dir / "identities" / "controller_1" / "cert.pem");
  const std::string key = slurp(dir / "identities" / "controller_1" / "key.pem");
  const std::string ca = slurp(dir / "ca" / "ca.pem");
  ASSERT_FALSE(cert.empty());

  // The old material: the permissions without the grants added since, signed by the same CA.
  const fs::path xml = dir / "permissions.xml";
  std::string old = slurp(xml);
  for (const char* topic : {"rt/usar/victim_candidates/batch", "rt/usar/sim_robot_states"}) {
    const std::string line = "<topic>" + std::string(topic) + "</topic>";
    ASSERT_TRUE(has(old, line)) << "the generated permissions lack " << topic;
    for (std::size_t at; (at = old.find(line)) != std::string::npos;) old.erase(at, line.size());
  }
  std::ofstream(xml) << old;
  const std::string sign = "openssl smime -sign -text -in " + xml.string() + " -out " + d +
                           "/permissions.p7s -signer " + d + "/ca/ca.pem -inkey " + d + "/ca/ca.key";
  ASSERT_EQ(shell(sign).code, 0);

  const Outcome updated = shell(init);
  ASSERT_EQ(updated.code, 0) << updated.out;
  EXPECT_TRUE(has(updated.out, "permissions.p7s updated and re-signed, keys and certificates kept")) << updated.out;
  EXPECT_TRUE(has(updated.out, "changed: controller_1 controller_2 sim")) << updated.out;
  EXPECT_TRUE(has(updated.out, "governance.p7s is up to date")) << updated.out;
  // What the participants load: the signed document verifies and carries the grants again.
  const Outcome signed_doc = shell("openssl smime -verify -text -in " + d + "/permissions.p7s -CAfile " + d + "/ca/ca.pem");
  ASSERT_EQ(signed_doc.code, 0) << "permissions.p7s does not verify against the CA";
  EXPECT_TRUE(has(signed_doc.out, "<topic>rt/usar/victim_candidates/batch</topic>"));
  EXPECT_TRUE(has(signed_doc.out, "<topic>rt/usar/sim_robot_states</topic>"));
  // The revoked identity stays out; the control: the others are in.
  EXPECT_FALSE(has(signed_doc.out, "operator_bob")) << "init gave the revoked operator_bob its grant back";
  EXPECT_TRUE(has(signed_doc.out, "<grant name=\"controller_2\">"));
  EXPECT_EQ(slurp(dir / "identities" / "controller_1" / "cert.pem"), cert);
  EXPECT_EQ(slurp(dir / "identities" / "controller_1" / "key.pem"), key);
  EXPECT_EQ(slurp(dir / "ca" / "ca.pem"), ca);

  // Up to date now: init again changes neither signed document.
  const std::string p7s = slurp(dir / "permissions.p7s");
  const Outcome again = shell(init);
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_TRUE(has(again.out, "permissions.p7s is up to date")) << again.out;
  EXPECT_EQ(slurp(dir / "permissions.p7s"), p7s) << "an up-to-date permissions.p7s was signed again";
}

}  // namespace
}  // namespace usar
