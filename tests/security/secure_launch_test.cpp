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

TEST(SecureLaunch, EveryProcessJoinsWithItsOwnIdentityAndTheSystemWorks) {
  testing::TempDir dir("usar_seclaunch");
  init(dir.path() / "sec", 3);  // the default plan: one controller process per robot
  const Profile t = load_profile("secure", {"dds.security.dir=" + (dir.path() / "sec").string(),
                                            "dds.security.identity=tests"});
  dds::Participant tests(t.dds, t.qos, t.time_scale(), "seclaunch_tests");
  Latest<msg::AttentionState_PubSubType> attention(tests, dds::topic::kAttention,
                                                    [](const msg::AttentionState_& a) { return a.robot_id(); });
  Latest<msg::FleetState_PubSubType> fleet(tests, dds::topic::kFleet, [](const msg::FleetState_&) { return "f"; });
  Process launch("seclaunch", "usar_launch", launch_args(dir.path() / "sec"));
  // The intervention service judges every robot from its controller's status and the sim's
  // frames; the bridge's fleet state lists every robot the controllers reported.
  const bool all = wait_until([&] {
    return attention.has("robot_1") && attention.has("robot_2") && attention.has("robot_3") &&
           fleet.has("f") && fleet.get("f").robots().size() == 3;
  }, 2 * kEventDeadline);
  EXPECT_TRUE(all) << "attention for robot_1/2/3: " << attention.has("robot_1") << attention.has("robot_2")
                    << attention.has("robot_3") << "; fleet: " << fleet.has("f") << " with "
                    << fleet.get("f").robots().size() << " robots\n" << launch.output();
  // The launcher's own monitor (identity "launcher") prints the robots' status lines.
  EXPECT_TRUE(wait_until([&] { return contains(launch.output(), "status      | robot_1"); }, kEventDeadline))
      << launch.output();
  EXPECT_EQ(launch.stop(10s), 0) << launch.output();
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
// through two of the launcher's 3-s status blocks after the states arrived.
TEST(SecureLaunch, TheLaunchersServiceStatesReachAReaderAndTheBridgeDecodesThem) {
  testing::TempDir dir("usar_seclaunch");
  init(dir.path() / "sec", 3);
  const Profile t = load_profile("secure", {"dds.security.dir=" + (dir.path() / "sec").string(),
                                            "dds.security.identity=tests"});
  dds::Participant tests(t.dds, t.qos, t.time_scale(), "seclaunch_services");
  testing::All<msg::ServiceState_PubSubType> states(tests, dds::topic::kServiceStates, 64, true);
  Process launch("seclaunch_services", "usar_launch", launch_args(dir.path() / "sec"));
  // sim, robot_1..3, intervention, hmi
  EXPECT_TRUE(wait_until([&] { return running(states).size() == 6; }, 2 * kEventDeadline))
      << running(states).size() << " of 6 services' states (reader matched " << states.matched() << ")\n"
      << launch.output();
  const std::size_t blocks = count_of(launch.output(), "status      | sim t=");
  EXPECT_TRUE(wait_until([&] { return count_of(launch.output(), "status      | sim t=") >= blocks + 2; }, kEventDeadline))
      << launch.output();
  EXPECT_EQ(count_of(launch.output(), kDecodeError), 0u) << launch.output();
  EXPECT_EQ(launch.stop(10s), 0) << launch.output();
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
