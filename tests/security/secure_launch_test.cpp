// `usar_launch secure` (docs/security.md, "Setup"): every process joins with its own identity
// (sim, controller_K, intervention, bridge, the launcher's monitor) and the whole system works;
// a plan that needs an identity the material lacks does not start, naming the missing file.
#include <gtest/gtest.h>
#include <unistd.h>
#include <usar_idl/alertsPubSubTypes.h>
#include <usar_idl/fleetPubSubTypes.h>
#include <usar_idl/launchPubSubTypes.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <set>

#include "system/profile/profile.h"
#include "tests/support/observer.h"
#include "tests/support/process.h"
#include "tests/support/temp_dir.h"

namespace usar {
namespace {

namespace fs = std::filesystem;
namespace msg = usar_msgs::msg::dds_;
using testing::kEventDeadline;
using testing::Latest;
using testing::Process;
using testing::wait_until;
using namespace std::chrono_literals;

// The launcher's output is its interface (tests/integration/launcher_test.cpp).
bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

void init(const fs::path& dir, int controllers) {
  const std::string cmd = testing::source_dir() + "/system/security/usar-security init --tests --controllers " +
                          std::to_string(controllers) + " --dir " + dir.string() + " >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

std::vector<std::string> launch_args(const fs::path& dir) {
  // --verbose: the status block the test reads (without a terminal the launcher prints a summary line)
  std::vector<std::string> a{"secure", "--verbose", "--set", "dds.security.dir=" + dir.string()};
  for (const auto& o : testing::port_overrides()) a.push_back(o);
  return a;
}

// Made again once when it did not come up (as in the test below: Fast DDS 2.9.1's pairs that
// authenticate and never pair, or diverge, are not restarted by the launcher; a stalled
// handshake is, within the run); fails only if both launches did not, with both outputs.
TEST(SecureLaunch, EveryProcessJoinsWithItsOwnIdentityAndTheSystemWorks) {
  testing::TempDir dir("usar_seclaunch");
  init(dir.path() / "sec", 3);  // the default plan: one controller process per robot
  const Profile t = load_profile("secure", {"dds.security.dir=" + (dir.path() / "sec").string(),
                                            "dds.security.identity=tests"});
  std::string earlier;
  for (int attempt = 1; attempt <= 2; ++attempt) {
    const std::string n = attempt == 1 ? "" : "_" + std::to_string(attempt);
    dds::Participant tests(t.dds, t.qos, t.time_scale(), "seclaunch_tests" + n);
    Latest<msg::AttentionState_PubSubType> attention(tests, dds::topic::kAttention,
                                                      [](const msg::AttentionState_& a) { return a.robot_id(); });
    Latest<msg::FleetState_PubSubType> fleet(tests, dds::topic::kFleet, [](const msg::FleetState_&) { return "f"; });
    Process launch("seclaunch" + n, "usar_launch", launch_args(dir.path() / "sec"));
    // The intervention service judges every robot from its controller's status and the sim's
    // frames; the bridge's fleet state lists every robot the controllers reported.
    const bool all = wait_until([&] {
      return attention.has("robot_1") && attention.has("robot_2") && attention.has("robot_3") &&
             fleet.has("f") && fleet.get("f").robots().size() == 3;
    }, 2 * kEventDeadline);
    // The launcher's own monitor (identity "launcher") prints the robots' status lines.
    const bool monitor =
        all && wait_until([&] { return contains(launch.output(), "status      | robot_1"); }, kEventDeadline);
    const std::string what = "attention for robot_1/2/3: " + std::to_string(attention.has("robot_1")) +
                             std::to_string(attention.has("robot_2")) + std::to_string(attention.has("robot_3")) +
                             "; fleet: " + std::to_string(fleet.has("f")) + " with " +
                             std::to_string(fleet.get("f").robots().size()) + " robots; the monitor's robot_1 line " +
                             (monitor ? "printed" : "missing") + "\n";
    const int stopped = launch.stop(10s);
    if (all && monitor && stopped == 0) {
      if (!earlier.empty()) std::cout << "[ note     ] the second launch passed; the first:\n" << earlier;
      return;
    }
    if (attempt == 2) {
      EXPECT_TRUE(all) << what << launch.output() << "--- the first launch: " << earlier;
      EXPECT_TRUE(monitor) << what;
      EXPECT_EQ(stopped, 0) << what;
    }
    earlier = what + launch.output();
  }
}

std::size_t count_of(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto at = s.find(what); at != std::string::npos; at = s.find(what, at + what.size())) ++n;
  return n;
}

// The services whose "running" state a reader of rt/usar/launch/services got.
std::set<std::string> running(const testing::All<msg::ServiceState_PubSubType>& states) {
  std::set<std::string> out;
  for (const auto& m : states.get())
    if (m.state() == msg::SERVICE_RUNNING) out.insert(m.service());
  return out;
}

constexpr const char* kDecodeError = "Error decoding encoded payload";

// The launcher's service states under DDS Security (docs/security.md, "Governance"): a reader of
// the tests identity gets every service's state, and the bridge (which forwards them to the
// console's services channel) decodes every sample: Fast DDS logs no decode error in the run,
// through two of the launcher's 3-s status blocks after the states arrived. The regression this
// guards (the states under a rule that signs their payload) fails every launch (the control
// below); Fast DDS 2.9.1's random divergence of one writer's keys (docs/security.md, "Open:
// secure participants that never converge") strikes one now and then, with decode errors and a
// stalled monitor alike: so a launch that fails is made again once (new processes, new
// handshakes), and the test fails only if both did, with both launches' output.
TEST(SecureLaunch, TheLaunchersServiceStatesReachAReaderAndTheBridgeDecodesThem) {
  testing::TempDir dir("usar_seclaunch");
  init(dir.path() / "sec", 3);
  const Profile t = load_profile("secure", {"dds.security.dir=" + (dir.path() / "sec").string(),
                                            "dds.security.identity=tests"});
  std::string earlier;
  for (int attempt = 1; attempt <= 2; ++attempt) {
    const std::string n = attempt == 1 ? "" : "_" + std::to_string(attempt);
    dds::Participant tests(t.dds, t.qos, t.time_scale(), "seclaunch_services" + n);
    testing::All<msg::ServiceState_PubSubType> states(tests, dds::topic::kServiceStates, 64, true);
    Process launch("seclaunch_services" + n, "usar_launch", launch_args(dir.path() / "sec"));
    // sim, robot_1..3, intervention, hmi
    const bool all_running = wait_until([&] { return running(states).size() == 6; }, 2 * kEventDeadline);
    const std::size_t blocks = count_of(launch.output(), "status      | sim t=");
    const bool monitor_went_on =
        all_running &&
        wait_until([&] { return count_of(launch.output(), "status      | sim t=") >= blocks + 2; }, kEventDeadline);
    const std::size_t decode_errors = count_of(launch.output(), kDecodeError);
    const int stopped = launch.stop(10s);
    if (all_running && monitor_went_on && decode_errors == 0 && stopped == 0) {
      if (!earlier.empty()) std::cout << "[ note     ] the second launch passed; the first:\n" << earlier;
      return;
    }
    const std::string what = std::to_string(running(states).size()) + " of 6 services' states (reader matched " +
                             std::to_string(states.matched()) + "), the monitor's status blocks " +
                             (monitor_went_on ? "went on" : "stopped") + ", " + std::to_string(decode_errors) +
                             " decode error(s), the launcher's exit " + std::to_string(stopped) + "\n";
    if (attempt == 2) {
      EXPECT_TRUE(all_running) << what << launch.output() << "--- the first launch: " << earlier;
      EXPECT_TRUE(monitor_went_on) << what;
      EXPECT_EQ(decode_errors, 0u) << what;
      EXPECT_EQ(stopped, 0) << what;
    }
    earlier = what + launch.output();
  }
}

// Control: with the governance of before (the service states under the catch-all rule, payload
// signed) every reader fails to decode them: the bridge logs the error at each heartbeat repair
// and the tests reader gets no state.
TEST(SecureLaunch, ControlWithTheirPayloadSignedNoReaderDecodesTheServiceStates) {
  testing::TempDir dir("usar_seclaunch");
  const fs::path kit = dir.path() / "sec";
  init(kit, 3);
  // The rule renamed away: the service states fall to the catch-all rule.
  const std::string resign = "sed -i 's|>rt/usar/launch/services<|>rt/usar/launch/unused<|' " +
                             (kit / "governance.xml").string() +
                             " && openssl smime -sign -text -in " + (kit / "governance.xml").string() + " -out " +
                             (kit / "governance.p7s").string() + " -signer " + (kit / "ca/ca.pem").string() +
                             " -inkey " + (kit / "ca/ca.key").string() + " >/dev/null 2>&1";
  ASSERT_EQ(std::system(resign.c_str()), 0) << resign;
  const Profile t = load_profile("secure", {"dds.security.dir=" + kit.string(), "dds.security.identity=tests"});
  dds::Participant tests(t.dds, t.qos, t.time_scale(), "seclaunch_services_control");
  testing::All<msg::ServiceState_PubSubType> states(tests, dds::topic::kServiceStates, 64, true);
  Process launch("seclaunch_services_control", "usar_launch", launch_args(kit));
  EXPECT_TRUE(wait_until([&] { return count_of(launch.output(), kDecodeError) >= 6; }, 2 * kEventDeadline))
      << launch.output();
  EXPECT_EQ(running(states).size(), 0u) << "reader matched " << states.matched();
  launch.stop(10s);
}

TEST(SecureLaunch, AMissingIdentityStopsTheStartNamingTheFile) {
  testing::TempDir dir("usar_seclaunch");
  init(dir.path() / "sec", 2);  // three controller processes need controller_3
  Process launch("seclaunch_missing", "usar_launch", launch_args(dir.path() / "sec"));
  const int rc = launch.wait(60s);
  const std::string out = launch.output();
  EXPECT_NE(rc, 0) << out;
  EXPECT_TRUE(contains(out, "identities/controller_3/cert.pem is missing")) << out;
}

}  // namespace
}  // namespace usar
