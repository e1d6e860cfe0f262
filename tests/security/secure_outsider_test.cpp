// An outsider under `usar_launch secure` (docs/security.md, "A peer that never answers its
// handshake"): security_hostile_peer announces an identity from another CA for the whole run.
// Every service whose GUID prefix is lower than the outsider's initiates the handshake, and the
// outsider drops the request (it cannot validate our certificate): that handshake never ends, the
// service's stall watch restarts it. With the bound (launch.restart.max_handshake_restarts: 3, per
// peer) each such service restarts at most 3 times for the outsider and once more with the
// outsider's stalls ignored from then on (a stall with any other peer still restarts it), and the
// system keeps working; the control, without the bound, shows the outsider restarting the bridge
// again and again.
//
// Every restarted bridge and robot_1 stalls with the outsider again, and the first case asserts
// it (a 4th restart for it): that is the product being right, not luck. In stop 27 one restarted
// bridge never stalled with it (run 4) while the outsider went on dropping that bridge's
// requests: the handshake was pending, not refused, and the bridge's watch did not know of the
// outsider, because it was attached to the participant after its creation and the outsider's
// answer to the new participant's first announcement came before it (docs/security.md, "A peer
// that never answers its handshake"). The watch is now the participant's listener from its
// creation (AServicesWatchHearsOfTheOutsiderHoweverLateTheServiceGoesOn), so a pending handshake
// with the outsider is always seen.
#include <gtest/gtest.h>
#include <usar_idl/simPubSubTypes.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "common/dds/peer_authentication.h"
#include "sim_service/config/world_yaml.h"
#include "sim_service/core/grid_rays.h"
#include "system/profile/profile.h"
#include "tests/support/observer.h"
#include "tests/support/peer_log.h"
#include "tests/support/process.h"
#include "tests/support/scripted_operator.h"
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

bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

// Whether one line of `s` contains both `a` and `b`.
bool line_with(const std::string& s, const std::string& a, const std::string& b) {
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);)
    if (contains(line, a) && contains(line, b)) return true;
  return false;
}

void run(const std::string& cmd) { ASSERT_EQ(std::system((cmd + " >/dev/null 2>&1").c_str()), 0) << cmd; }

std::string script() { return testing::source_dir() + "/system/security/usar-security"; }

// A stall is noticed after this (wall s): short, so that the bound is reached within the test.
constexpr const char* kStallTimeout = "launch.restart.handshake_timeout_s=3";

// The launcher's line for the n-th handshake restart of `service` (RestartPolicy::on_death).
std::string handshake_restart(const std::string& service, const std::string& nth) {
  return service + " ended (code 75), a stalled DDS Security handshake: restarting it in 0.5 s (" + nth +
         " handshake restart";
}

class HostilePeer : public ::testing::Test {
 protected:
  void SetUp() override {
    // Ours: 3 controller identities and the tests identity; the outsider's: another CA.
    run(script() + " init --tests --controllers 3 --dir " + ours_.string());
    run(script() + " init --operators alice --controllers 1 --dir " + rogue_.string());
    // The outsider announces operator_alice of the other CA (GUID prefix db.1a..., derived from
    // its subject): above the bridge's (b0.eb...) and robot_1's (9d.92...), so those two initiate
    // and stall; robot_2's (eb.68...) is above it: the outsider initiates and robot_2 refuses it.
    // Its log is the case's own (secout_hostile_<case>.<pid>.log): both cases run in one process.
    hostile_ = std::make_unique<Process>(
        std::string("secout_hostile_") + ::testing::UnitTest::GetInstance()->current_test_info()->name(),
        "security_hostile_peer",
        std::vector<std::string>{"--profile", "secure", "--set", "dds.security.dir=" + rogue_.string(), "--set",
                                 "dds.security.identity=operator_alice"});
    ASSERT_TRUE(wait_until([&] { return contains(hostile_->output(), "outsider hostile_operator_alice"); },
                           kEventDeadline)) << hostile_->output();
    // "outsider hostile_operator_alice <GUID prefix>": the key of the launcher's bound for it.
    std::istringstream line(hostile_->output().substr(hostile_->output().find("outsider hostile_operator_alice")));
    std::string word, name;
    line >> word >> name >> prefix_;
    ASSERT_FALSE(prefix_.empty()) << hostile_->output();
  }

  std::unique_ptr<Process> launch(const std::string& name, const std::vector<std::string>& sets) {
    std::vector<std::string> a{"secure", "--verbose", "--set", "dds.security.dir=" + ours_.string()};
    for (const auto& s : sets) a.insert(a.end(), {"--set", s});
    for (const auto& o : testing::port_overrides()) a.push_back(o);
    return std::make_unique<Process>(name, "usar_launch", a);
  }

  testing::TempDir dir_{"usar_secout"};
  fs::path ours_ = dir_.path() / "ours";
  fs::path rogue_ = dir_.path() / "rogue";
  std::unique_ptr<Process> hostile_;
  std::string prefix_;  // the outsider's GUID prefix
};

// A waypoint robot_1 can drive straight to from `from`: 2.5 m away, inside the arena, with a
// straight corridor as wide as its body and 0.3 m either side free of the world's static boxes.
// A goal across the arena (the test's choice before) lay behind a structure in 1 run of 15 and left
// robot_1 in a local minimum of its motor schemas, standing at 0 m/s: what this part checks is the
// command path through the restarted bridge and controller, not navigation.
std::optional<Vec2> straight_goal(const Profile& p, const Vec2& from) {
  const sim::World w = sim::make_world(p.world);
  sim::GridRays rays(sim::static_boxes(w), p.sim.robot.size_m);
  const double half = p.sim.robot.size_m / 2 + 0.3, reach = 2.5, margin = 1.0;
  for (int k = 0; k < 16; ++k) {
    const double a = k * kPi / 8;
    const Vec2 dir(std::cos(a), std::sin(a)), side(-dir.y(), dir.x());
    const Vec2 goal = from + reach * dir;
    if (goal.x() < margin || goal.y() < margin || goal.x() > w.width - margin || goal.y() > w.height - margin) continue;
    bool free = true;
    for (const double o : {-half, 0.0, half}) free = free && rays.line_of_sight(from + o * side, goal + o * side);
    if (free) return goal;
  }
  return std::nullopt;
}

// The test's own view of the system: a tests participant with ground truth and a scripted
// operator. Made again (a new participant, new handshakes) when it got no ground truth: the
// services stalled with the outsider are restarted by the launcher, the test's participant only
// by the test (the Fast DDS 2.9.1 stall can strike it too: docs/security.md).
struct TestsView {
  TestsView(const Profile& t, const std::string& name)
      : participant(t.dds, t.qos, t.time_scale(), name),
        peers(participant),
        truth(participant, dds::topic::kTruthRobots, [](const msg::GroundTruthRobot_& g) { return g.robot_id(); }),
        op(participant, "alice") {}
  dds::Participant participant;
  testing::PeerLog peers;
  Latest<msg::GroundTruthRobot_PubSubType> truth;
  testing::ScriptedOperator op;
};

TEST_F(HostilePeer, NeverAnsweringCostsEachServiceBoundedRestartsAndTheSystemKeepsWorking) {
  const Profile t = load_profile("secure", {"dds.security.dir=" + ours_.string(), "dds.security.identity=tests"});
  auto view = std::make_unique<TestsView>(t, "secout_tests");
  const auto sys = launch("secout_bounded", {kStallTimeout});
  // The bridge and robot_1 stall with the outsider again after every restart, until the bound.
  const std::string past = " with 'hostile_operator_alice' (" + prefix_ +
                           "); launch.restart.max_handshake_restarts: 3 per peer) with that peer's stalls ignored "
                           "from now on (a stall with any other peer still restarts it)";
  for (const std::string s : {"hmi", "robot_1"})
    ASSERT_TRUE(wait_until([&] { return contains(sys->output(), handshake_restart(s, "4th") + past); },
                           4 * kEventDeadline)) << s << " never got past its bound for the outsider\n" << sys->output() << hostile_->output();
  ASSERT_TRUE(wait_until([&] {
    return contains(sys->output(), "hmi: bridge running (restarted 4 times") &&
           contains(sys->output(), "robot_1: controller running (restarted 4 times");
  }, kEventDeadline)) << sys->output();
  // What each service logged names the outsider; past the bound, the restarted service says once
  // that it ignores the outsider's stall.
  EXPECT_TRUE(contains(sys->output(), "the handshake of 'usar_hmi_bridge' with 'hostile_operator_alice'")) << sys->output();
  for (const std::string self : {"usar_hmi_bridge", "usar_controller_robot_1"})
    EXPECT_TRUE(wait_until([&] {
      return line_with(sys->output(), "the handshake of '" + self + "' with 'hostile_operator_alice' (" + prefix_ + ")",
                       "; ignored: the launcher restarted this service for that peer");
    }, kEventDeadline)) << self << "\n" << sys->output();

  if (!wait_until([&] { return view->truth.has("robot_1"); }, kEventDeadline)) {
    const std::string first = view->peers.str();
    view = std::make_unique<TestsView>(t, "secout_tests_2");
    ASSERT_TRUE(wait_until([&] { return view->truth.has("robot_1"); }, kEventDeadline))
        << "twice no ground truth; the first participant's peers:\n" << first << view->peers.str() << sys->output();
  }
  auto& truth = view->truth;
  auto& op = view->op;
  // The system works through the bridge: robot_1 drives towards a waypoint it can drive straight to.
  const msg::GroundTruthRobot_ start = truth.get("robot_1");
  const auto goal = straight_goal(t, Vec2(start.pose().x(), start.pose().y()));
  ASSERT_TRUE(goal) << "no free straight line of 2.5 m from robot_1 at (" << start.pose().x() << ", "
                    << start.pose().y() << ")";
  const double gx = goal->x(), gy = goal->y();
  const auto dist = [&](const msg::GroundTruthRobot_& g) { return std::hypot(g.pose().x() - gx, g.pose().y() - gy); };
  ASSERT_TRUE(op.matched() || wait_until([&] { return op.matched(); }, kEventDeadline)) << sys->output();
  std::optional<testing::ScriptedOperator::Reply> last;
  const auto accepted = op.until_accepted([&] { return op.waypoint("robot_1", gx, gy); }, &last);
  ASSERT_TRUE(accepted) << "the bridge did not accept a waypoint: " << (last ? last->reason() : "no reply") << "\n"
                        << sys->output();
  const double d0 = dist(start);
  EXPECT_TRUE(wait_until([&] { return dist(truth.get("robot_1")) < d0 - 1.5; }, 2 * kEventDeadline))
      << "robot_1 did not approach its waypoint: " << d0 << " m -> " << dist(truth.get("robot_1")) << " m\n"
      << sys->output();

  // Bounded as documented: no service restarted a 5th time for the outsider (a stall with a
  // legitimate peer still restarts it, counted apart), the bridge is not down, the run was not stopped.
  const std::string out = sys->output();
  EXPECT_FALSE(contains(out, "(5th handshake restart with 'hostile_operator_alice'")) << out;
  EXPECT_FALSE(contains(out, "bridge down")) << out;
  EXPECT_FALSE(contains(out, "stopping the other services")) << out;
  EXPECT_TRUE(sys->alive()) << out;
  EXPECT_EQ(sys->stop(10s), 0) << sys->output();
  EXPECT_TRUE(contains(sys->output(), "all services stopped cleanly")) << sys->output();
}

// Control: without the bound (as many handshake restarts as the configuration allows), the same
// outsider restarts the bridge past the 4th time: the check above can fail.
TEST_F(HostilePeer, WithoutTheBoundTheOutsiderKeepsRestartingTheBridge) {
  const auto sys = launch("secout_unbounded", {kStallTimeout, "launch.restart.max_handshake_restarts=1000"});
  EXPECT_TRUE(wait_until([&] { return contains(sys->output(), handshake_restart("hmi", "5th")); }, 5 * kEventDeadline))
      << sys->output() << hostile_->output();
  EXPECT_FALSE(contains(sys->output(), "stalls ignored from now on")) << sys->output();
  sys->stop(10s);
}

// The cause of a restarted bridge that never stalled with the outsider (stop 27): a service's
// watch must hear of the outsider even when the outsider answered the new participant's first
// announcement before the service got on (a loaded machine: the service preempted right after
// creating its participant). The participant is made with the watch as its listener; the
// service then does other things for 1 s, by which time the outsider's answer has come (it
// announces every 0.5 s); the stall is still seen. Made the former way (the watch attached
// after those 1 s), the outsider's discovery is missed and no stall ever comes (checked by hand).
TEST_F(HostilePeer, AServicesWatchHearsOfTheOutsiderHoweverLateTheServiceGoesOn) {
  // The bridge's identity: its GUID prefix (b0.eb...) is below the outsider's, so it initiates.
  Profile b = load_profile("secure", {"dds.security.dir=" + ours_.string(), "dds.security.identity=bridge"});
  b.dds.security.handshake_timeout_s = 3.0;
  std::mutex m;
  std::string why;
  dds::PeerAuthentication peers(b.dds.security, "secout_watch", [&](const std::string& w) {
    std::lock_guard<std::mutex> l(m);
    why = w;
  });
  dds::Participant participant(b.dds, b.qos, b.time_scale(), "secout_watch", peers.listener());
  std::this_thread::sleep_for(1s);  // the service busy after its participant's creation, as under load
  const auto said = [&] {
    std::lock_guard<std::mutex> l(m);
    return why;
  };
  const bool stalled = wait_until([&] { return !said().empty(); }, kEventDeadline);
  std::string pending;  // whom the watch knows of and has not seen authenticated
  for (const auto& n : peers.not_authenticated()) pending += " " + n;
  EXPECT_TRUE(stalled) << "no stall with the outsider; not authenticated:" << pending << "\n"
      << hostile_->output();
  EXPECT_TRUE(contains(said(), "with 'hostile_operator_alice' (" + prefix_ + ")")) << said();
}

}  // namespace
}  // namespace usar
