// DDS Security (issue 18, item 1; docs/security.md): outsiders of the `secure` profile discover
// nothing and cannot move a robot, an operator identity cannot write what only the controllers
// and the bridge may, certificates from another CA, expired or revoked are refused, and an
// encrypted topic carries no plaintext on the wire. Each check has its control case: the same
// peer against the default profile, a valid identity, a plain capture.
#include <arpa/inet.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <netinet/ip.h>
#include <sys/socket.h>
#include <unistd.h>
#include <usar_idl/alertsPubSubTypes.h>
#include <usar_idl/behaviourPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/mapPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>
#include <usar_idl/victimsPubSubTypes.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "common/core/rtps_ports.h"
#include "system/profile/profile.h"
#include "tests/support/observer.h"
#include "tests/support/peer_log.h"
#include "tests/support/process.h"

namespace usar {
namespace {

namespace fs = std::filesystem;
namespace msg = usar_msgs::msg::dds_;
using testing::All;
using testing::kEventDeadline;
using testing::Latest;
using testing::PeerLog;
using testing::Process;
using testing::wait_until;
using namespace std::chrono_literals;

std::string script() { return testing::source_dir() + "/system/security/usar-security"; }

void run(const std::string& cmd) {
  ASSERT_EQ(std::system((cmd + " >/dev/null 2>&1").c_str()), 0) << cmd;
}

// The material, made once per test binary: ours (CA, the roles, operator alice, tests, an
// expired and a revoked operator) and another CA's (same names, other keys).
struct Material {
  fs::path ours, rogue, revoked_kit, ours_old_crl;
};

const Material& material() {
  static const Material m = [] {
    Material out;
    const fs::path base = fs::temp_directory_path() / ("usar_secdds_" + std::to_string(::getpid()));
    fs::remove_all(base);
    struct RemovedAtExit {
      fs::path path;
      ~RemovedAtExit() {
        std::error_code ec;  // never throws at exit; a leftover directory is harmless
        fs::remove_all(path, ec);
      }
    };
    static RemovedAtExit removed{base};
    out.ours = base / "ours";
    out.rogue = base / "rogue";
    out.revoked_kit = base / "revoked_kit";
    const std::string s = script();
    // controller_K hosts robot_K (the default plan): controller_1 may command robot_1 only.
    run(s + " init --dir " + out.ours.string() + " --operators alice,mallory --controllers 3 --tests");
    run(s + " issue operator_expired --role operator --start 20200101000000Z --end 20200102000000Z --dir " +
        out.ours.string());
    run(s + " init --dir " + out.rogue.string() + " --operators alice --controllers 1 --tests");
    // mallory keeps a copy of the material as it was before her revocation (permissions with
    // her grant, a CRL without her certificate): what an insider who was let go still holds.
    fs::copy(out.ours, out.revoked_kit, fs::copy_options::recursive);
    run(s + " revoke operator_mallory --dir " + out.ours.string());
    // Ours after the revocation but with the CRL from before it: the control that shows the
    // CRL, not the re-signed permissions, is what keeps her kit out.
    out.ours_old_crl = base / "ours_old_crl";
    fs::copy(out.ours, out.ours_old_crl, fs::copy_options::recursive);
    fs::copy_file(out.revoked_kit / "ca" / "crl.pem", out.ours_old_crl / "ca" / "crl.pem",
                  fs::copy_options::overwrite_existing);
    return out;
  }();
  return m;
}

std::vector<std::string> secure_set(const fs::path& dir, const std::string& identity) {
  return {"--set", "dds.security.dir=" + dir.string(), "--set", "dds.security.identity=" + identity};
}

Profile secure_profile(const fs::path& dir, const std::string& identity) {
  return load_profile("secure", {"dds.security.dir=" + dir.string(), "dds.security.identity=" + identity});
}

std::vector<std::string> service_args(bool secure, const std::string& identity) {
  std::vector<std::string> a{"--profile", secure ? "secure" : "default"};
  if (secure)
    for (const auto& s : secure_set(material().ours, identity)) a.push_back(s);
  return a;
}

double moved(const msg::GroundTruthRobot_& a, const msg::GroundTruthRobot_& b) {
  return std::hypot(a.pose().x() - b.pose().x(), a.pose().y() - b.pose().y());
}

// A sim (no controllers: its robots stand still) and the test's own observer of ground truth
// (the tests identity under secure).
class OutsiderTest : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override {
    secure_ = GetParam();
    observer_profile_ = secure_ ? secure_profile(material().ours, "tests") : load_profile("default");
    observer_ = std::make_unique<dds::Participant>(observer_profile_.dds, observer_profile_.qos,
                                                   observer_profile_.time_scale(), "secdds_observer");
    truth_ = std::make_unique<Latest<msg::GroundTruthRobot_PubSubType>>(
        *observer_, dds::topic::kTruthRobots, [](const msg::GroundTruthRobot_& t) { return t.robot_id(); });
    sim_ = std::make_unique<Process>(secure_ ? "secdds_sim_secure" : "secdds_sim_plain", "usar_sim",
                                     service_args(secure_, "sim"));
    ASSERT_TRUE(wait_until([&] { return truth_->has("robot_2"); }, kEventDeadline)) << sim_->output();
  }

  // True if robot_2 moved more than 0.2 m from `start` before `done()` (then waits for 20 more
  // ground-truth samples: the sim had the time to apply what arrived).
  bool moves_before(const msg::GroundTruthRobot_& start, const std::function<bool()>& done) {
    bool moved_away = false;
    wait_until([&] {
      moved_away = moved(truth_->get("robot_2"), start) > 0.2;
      return moved_away || done();
    }, kEventDeadline + 30s);
    if (moved_away) return true;
    const std::size_t n = truth_->count("robot_2");
    wait_until([&] { return truth_->count("robot_2") >= n + 20; }, kEventDeadline);
    return moved(truth_->get("robot_2"), start) > 0.2;
  }

  bool secure_ = false;
  Profile observer_profile_;
  std::unique_ptr<dds::Participant> observer_;
  std::unique_ptr<Latest<msg::GroundTruthRobot_PubSubType>> truth_;
  std::unique_ptr<Process> sim_;
};

TEST_P(OutsiderTest, AFastDdsParticipantWithoutIdentityDiscoversNothingAndCannotMoveARobot) {
  const Profile plain = load_profile("default");  // no security: the outsider
  dds::Participant outsider(plain.dds, plain.qos, plain.time_scale(), "secdds_outsider");
  std::atomic<int> matched{0};
  dds::Writer<msg::VelocityCommand_PubSubType>::Options wo;
  wo.on_matched = [&](int n) { matched = n; };
  dds::Writer<msg::VelocityCommand_PubSubType> cmd(outsider, dds::topic::kCmdVel, wo);
  Latest<msg::SimClock_PubSubType> clock(outsider, dds::topic::kClock, [](const msg::SimClock_&) { return "c"; });
  const auto start = truth_->get("robot_2");
  std::uint64_t k = 0;
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    msg::VelocityCommand_ c;
    c.robot_id("robot_2");
    c.linear(0.3);
    while (!stop) {
      c.tick(k++);
      cmd.write(c);
      std::this_thread::sleep_for(100ms);
    }
  });
  // Secure: 50 commands (5 s, more than the 10 commands the plain sim needs to move 0.2 m).
  const bool robot_moved = moves_before(start, [&] { return k >= 50; });
  stop = true;
  writer.join();
  if (secure_) {
    EXPECT_FALSE(robot_moved) << "robot_2 obeyed an unauthenticated participant\n" << sim_->output();
    EXPECT_EQ(matched.load(), 0) << "the sim's command reader matched an unauthenticated writer";
    EXPECT_FALSE(clock.has("c")) << "an unauthenticated reader received the sim's clock";
  } else {
    EXPECT_TRUE(robot_moved) << "control: robot_2 did not move under the default profile\n" << sim_->output();
    EXPECT_GT(matched.load(), 0);
    EXPECT_TRUE(clock.has("c"));
  }
}

TEST_P(OutsiderTest, ACycloneParticipantWithoutIdentityCannotMoveARobot) {
  if (!fs::exists(testing::bin("cyclone_peer"))) GTEST_FAIL() << "cyclone_peer is not built (Cyclone DDS missing)";
  const auto start = truth_->get("robot_2");
  Process cyclone(secure_ ? "secdds_cyclone_secure" : "secdds_cyclone_plain", "cyclone_peer",
                  {"write-cmd", "robot_2", "5", "0.3"});
  const bool robot_moved = moves_before(start, [&] { return !cyclone.alive(); });
  if (secure_)
    EXPECT_FALSE(robot_moved) << "robot_2 obeyed an unauthenticated Cyclone DDS participant\n" << cyclone.output();
  else
    EXPECT_TRUE(robot_moved) << "control: robot_2 did not move under the default profile\n" << cyclone.output();
}

INSTANTIATE_TEST_SUITE_P(Profiles, OutsiderTest, ::testing::Values(true, false),
                         [](const auto& p) { return p.param ? "Secure" : "Plain"; });

// A controller only for its own robots (docs/security.md): velocity commands travel in one
// partition per robot; controller_K's grant names only robot_K's (the material above).
dds::Writer<msg::VelocityCommand_PubSubType>::Options in_partition_of(const std::string& robot) {
  dds::Writer<msg::VelocityCommand_PubSubType>::Options o;
  o.partitions = {dds::robot_partition(robot)};
  return o;
}

TEST(RobotPartitions, AControllerIdentityCanCreateACommandWriterOnlyInItsOwnRobotsPartition) {
  using CmdWriter = dds::Writer<msg::VelocityCommand_PubSubType>;
  const Profile one = secure_profile(material().ours, "controller_1");
  dds::Participant controller_1(one.dds, one.qos, one.time_scale(), "secdds_controller_1");
  EXPECT_THROW(CmdWriter(controller_1, dds::topic::kCmdVel, in_partition_of("robot_3")), std::runtime_error)
      << "controller_1 created a writer in robot_3's partition";
  EXPECT_THROW(CmdWriter(controller_1, dds::topic::kCmdVel), std::runtime_error)
      << "controller_1 created a command writer outside every robot's partition";
  EXPECT_NO_THROW(CmdWriter(controller_1, dds::topic::kCmdVel, in_partition_of("robot_1")))
      << "control: controller_1 could not create a writer in its own robot's partition";
  // Control for the refusal of robot_3's partition: its own controller may.
  const Profile three = secure_profile(material().ours, "controller_3");
  dds::Participant controller_3(three.dds, three.qos, three.time_scale(), "secdds_controller_3");
  EXPECT_NO_THROW(CmdWriter(controller_3, dds::topic::kCmdVel, in_partition_of("robot_3")));
  EXPECT_THROW(CmdWriter(controller_3, dds::topic::kCmdVel, in_partition_of("robot_1")), std::runtime_error);
}

// A batch has its per-robot topic's grant: `owner` may write both; each of `others` may write
// neither and may read the batch.
template <typename BatchType, typename PerRobotType>
void expect_only_the_owner_writes(const std::string& owner, std::string_view batch, std::string_view per_robot,
                                  const std::vector<std::string>& others) {
  const Profile w = secure_profile(material().ours, owner);
  dds::Participant writer(w.dds, w.qos, w.time_scale(), "secdds_batch_" + owner);
  EXPECT_NO_THROW((dds::Writer<BatchType>(writer, batch))) << owner << " may not write " << batch;
  EXPECT_NO_THROW((dds::Writer<PerRobotType>(writer, per_robot))) << owner << " may not write " << per_robot;
  for (const auto& identity : others) {
    const Profile o = secure_profile(material().ours, identity);
    dds::Participant other(o.dds, o.qos, o.time_scale(), "secdds_batch_" + identity);
    EXPECT_THROW((dds::Writer<BatchType>(other, batch)), std::runtime_error) << identity << " wrote " << batch;
    EXPECT_THROW((dds::Writer<PerRobotType>(other, per_robot)), std::runtime_error)
        << identity << " wrote " << per_robot;
    EXPECT_NO_THROW((dds::Reader<BatchType>(other, batch))) << identity << " may not read " << batch;
  }
}

// The controllers' candidates batch (controller.publish.candidates) has the per-robot topic's
// grant: a controller identity may write both, the bridge (which reads them) and an operator
// neither. Controls: the refusals hold for the per-robot topic too, and the bridge writes its own.
TEST(CandidatesBatch, OnlyAControllerIdentityMayWriteTheCandidatesBatchAsThePerRobotTopic) {
  expect_only_the_owner_writes<msg::VictimCandidatesBatch_PubSubType, msg::VictimCandidates_PubSubType>(
      "controller_1", dds::topic::kVictimCandidatesBatch, dds::topic::kVictimCandidates, {"bridge", "operator_alice"});
  const Profile b = secure_profile(material().ours, "bridge");
  dds::Participant bridge(b.dds, b.qos, b.time_scale(), "secdds_batch_bridge_own");
  EXPECT_NO_THROW(dds::Writer<msg::VictimRecord_PubSubType>(bridge, dds::topic::kVictimRegistry))
      << "control: the bridge identity writes its own topics";
}

// The sim's actuator states (sim.publish.robot_states): the sim identity may write the batch
// (batch, both) beside the per-robot topic (every mode); the services that read the batch (the
// intervention service, the bridge) and a controller may read it and not write it. Control: the
// intervention identity writes its own.
TEST(SimRobotStates, OnlyTheSimMayWriteTheStatesBatchAsThePerRobotTopicItsReadersReadIt) {
  expect_only_the_owner_writes<msg::SimRobotStates_PubSubType, msg::SimRobotState_PubSubType>(
      "sim", dds::topic::kSimRobotStates, dds::topic::kSimRobotState, {"intervention", "bridge", "controller_1"});
  const Profile i = secure_profile(material().ours, "intervention");
  dds::Participant intervention(i.dds, i.qos, i.time_scale(), "secdds_states_intervention_own");
  EXPECT_NO_THROW(dds::Writer<msg::Alert_PubSubType>(intervention, dds::topic::kAlerts))
      << "control: the intervention identity writes its own topics";
}

// controller_1 may write robot_1's partition; a command there that names robot_3 must not move
// robot_3, while the same command through robot_3's partition (controller_3) does.
TEST(RobotPartitions, ACommandForRobot3ThroughRobot1sPartitionDoesNotMoveItThroughItsOwnItDoes) {
  const Profile obs = secure_profile(material().ours, "tests");
  dds::Participant observer(obs.dds, obs.qos, obs.time_scale(), "secdds_partition_observer");
  Latest<msg::GroundTruthRobot_PubSubType> truth(observer, dds::topic::kTruthRobots,
                                                 [](const msg::GroundTruthRobot_& t) { return t.robot_id(); });
  Process sim("secdds_partition_sim", "usar_sim", service_args(true, "sim"));
  ASSERT_TRUE(wait_until([&] { return truth.has("robot_3"); }, kEventDeadline)) << sim.output();
  const auto start = truth.get("robot_3");

  // Writes robot_3's commands through `robot`'s partition as `identity` until `done()`.
  auto command_robot_3 = [&](const std::string& identity, const std::string& robot, const std::function<bool()>& done) {
    const Profile p = secure_profile(material().ours, identity);
    dds::Participant ctl(p.dds, p.qos, p.time_scale(), "secdds_" + identity);
    dds::Writer<msg::VelocityCommand_PubSubType> cmd(ctl, dds::topic::kCmdVel, in_partition_of(robot));
    EXPECT_TRUE(wait_until([&] { return cmd.matched() > 0; }, kEventDeadline))
        << identity << ": the sim's reader of " << robot << "'s partition never matched\n" << sim.output();
    msg::VelocityCommand_ c;
    c.robot_id("robot_3");
    c.linear(0.3);
    std::uint64_t k = 0;
    wait_until([&] {
      c.tick(k++);
      cmd.write(c);
      return done();
    }, kEventDeadline + 30s);
    return k;
  };

  // The attack: until the sim says it refused one and then 30 more commands were sent.
  std::uint64_t sent = 0, after_refusal = 0;
  sent = command_robot_3("controller_1", "robot_1", [&] {
    if (after_refusal == 0 && sim.output().find("arrived through robot/robot_1") != std::string::npos) after_refusal = 1;
    return after_refusal > 0 && ++after_refusal > 30;
  });
  ASSERT_GT(after_refusal, 30u) << "the sim never reported the refusal (" << sent << " commands sent)\n" << sim.output();
  const std::size_t n = truth.count("robot_3");
  ASSERT_TRUE(wait_until([&] { return truth.count("robot_3") >= n + 20; }, kEventDeadline));
  EXPECT_LT(moved(truth.get("robot_3"), start), 0.05)
      << "robot_3 obeyed a command that came through robot_1's partition\n" << sim.output();

  // The control: the same command through robot_3's own partition, by its own controller.
  bool moved_away = false;
  command_robot_3("controller_3", "robot_3", [&] { return moved_away = moved(truth.get("robot_3"), start) > 0.2; });
  EXPECT_TRUE(moved_away) << "control: robot_3 did not move through its own partition\n" << sim.output();
}

// The whole path an operator uses: sim, one controller and the bridge, all secure. Fast DDS
// 2.9.1 now and then leaves two of the services unpaired for good after they started together
// (the bridge never hears robot_1's controller: docs/security.md, "Open: secure participants
// that never converge"); the suite starts on a system whose services reached each other, as a
// person would restart one that did not (the launcher restarts a stalled handshake by itself),
// up to kStarts times, and says what each start lacked.
class SecureSystemTest : public ::testing::Test {
 protected:
  static constexpr int kStarts = 3;
  static void SetUpTestSuite();
  static void TearDownTestSuite() { stop_services(); }
  void SetUp() override {
    if (!converged_) GTEST_FAIL() << "the secure services never reached each other in " << kStarts << " starts:\n" << starts_;
    if (!starts_.empty()) std::cout << "[ note     ] the services converged at a later start; earlier:\n" << starts_;
  }
  static void start_services(int n);
  static void stop_services() {
    delete bridge_;
    delete controller_;
    delete sim_;
    bridge_ = nullptr;
    controller_ = nullptr;
    sim_ = nullptr;
  }
  static std::string services();
  // A participant whose own material is complete but that the system must not let in.
  void expect_refused(const Profile& intruder_profile, const std::string& what);
  static Process* sim_;
  static Process* controller_;
  static Process* bridge_;
  static bool converged_;
  static std::string starts_;  // what each start that did not converge lacked
};
Process* SecureSystemTest::sim_ = nullptr;
Process* SecureSystemTest::controller_ = nullptr;
Process* SecureSystemTest::bridge_ = nullptr;
bool SecureSystemTest::converged_ = false;
std::string SecureSystemTest::starts_;

// The n-th start (its own log files).
void SecureSystemTest::start_services(int n) {
  std::vector<std::string> base = service_args(true, "");
  for (const auto& o : testing::port_overrides()) base.push_back(o);
  auto with = [&](const std::string& id) {
    auto a = base;
    a.push_back("--set");
    a.push_back("dds.security.identity=" + id);
    return a;
  };
  const std::string suffix = n == 1 ? "" : "_" + std::to_string(n);
  sim_ = new Process("secdds_sys_sim" + suffix, "usar_sim", with("sim"));
  auto ctl = with("controller_1");
  ctl.insert(ctl.end(), {"--robots", "robot_1"});
  controller_ = new Process("secdds_sys_controller" + suffix, "usar_controller", ctl);
  bridge_ = new Process("secdds_sys_bridge" + suffix, "usar_bridge", with("bridge"));
}

// The services' logs, for failure messages.
std::string SecureSystemTest::services() {
  return "--- sim ---\n" + sim_->output() + "\n--- controller ---\n" + controller_->output() + "\n--- bridge ---\n" +
         bridge_->output();
}

// One request through the bridge: its reply, if any, and what the requester's endpoints matched.
struct Request {
  std::optional<msg::CommandReply_> reply;
  std::string matched;
};

// Sets robot_1 teleoperated through the bridge with `p`'s identity (idempotent): one command,
// sent again under a fresh id only if no reply came (the reply writer may match late). The bridge
// holds its forward until robot_1's controller's reader matched (docs/operator-api.md, "After a
// controller starts"), so its first verdict is the controller's.
Request set_teleoperated(dds::Participant& p, const std::string& op) {
  dds::Writer<msg::ModeCommand_PubSubType> mode(p, dds::topic::kOpMode);
  All<msg::CommandReply_PubSubType> replies(p, dds::topic::kOpReplies);
  Request out;
  out.reply = testing::request(replies, [&](const std::string& id) {
    msg::ModeCommand_ m;
    m.command_id(id);
    m.operator_id(op);
    m.robot_id("robot_1");
    m.action(msg::MODE_ACTION_SET_MODE);
    m.mode(msg::MODE_TELEOPERATED);
    mode.write(m);
  });
  out.matched = "its mode writer matched " + std::to_string(mode.matched()) + " reader(s), its reply reader " +
                std::to_string(replies.matched()) + " writer(s), " + std::to_string(replies.size()) + " replies";
  return out;
}

// Fast DDS 2.9.1 now and then never completes a new secure participant's handshake with one of
// the services, or never pairs its endpoints after it (docs/security.md, "Open: secure
// participants that never converge"). So a valid operator whose request got no reply at all is
// made again, once, as a person would restart the tool: the new participant must get its reply.
// What the first one saw stays in `first_attempt` for the failure message.
struct ValidOperator {
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<PeerLog> peers;
  Request request;
  std::string first_attempt;
  std::string str() const { return request.matched + "\n" + peers->str() + first_attempt; }
};

ValidOperator valid_operator(const Profile& op, const std::string& name) {
  ValidOperator v;
  for (int attempt = 1; attempt <= 2; ++attempt) {
    v.peers.reset();
    v.participant = std::make_unique<dds::Participant>(op.dds, op.qos, op.time_scale(), name + "_" + std::to_string(attempt));
    v.peers = std::make_unique<PeerLog>(*v.participant);
    v.request = set_teleoperated(*v.participant, "alice");
    if (v.request.reply) break;
    v.first_attempt = "first participant, no reply: " + v.request.matched + "\n" + v.peers->str();
  }
  return v;
}

// A start converged when robot_1's map reaches a tests participant and, merged, comes back from
// the bridge (so the bridge hears the controller, which hears the sim), and a valid operator's
// command through the bridge is accepted by robot_1's controller (the path both ways).
void SecureSystemTest::SetUpTestSuite() {
  const Profile t = secure_profile(material().ours, "tests");
  const Profile op = secure_profile(material().ours, "operator_alice");
  for (int n = 1; n <= kStarts; ++n) {
    start_services(n);
    std::string lacked;
    {
      dds::Participant tests(t.dds, t.qos, t.time_scale(), "secdds_start_" + std::to_string(n));
      PeerLog peers(tests);
      Latest<msg::MapUpdate_PubSubType> robot_map(tests, dds::topic::kMapUpdates,
                                                  [](const msg::MapUpdate_& m) { return m.source(); });
      // Keyed "m" once the merged map has a grid: the bridge merged a controller's map into it.
      Latest<msg::MapUpdate_PubSubType> merged(tests, dds::topic::kMergedMap,
                                               [](const msg::MapUpdate_& m) { return m.info().width() > 0 ? "m" : "-"; });
      if (!wait_until([&] { return robot_map.has("robot_1") && merged.has("m"); }, kEventDeadline))
        lacked = "robot_1's map " + std::string(robot_map.has("robot_1") ? "arrived" : "missing") + " (reader matched " +
                 std::to_string(robot_map.matched()) + "), the merged map with a grid " +
                 (merged.has("m") ? "arrived" : merged.has("-") ? "missing (only empty ones)" : "missing") +
                 " (reader matched " + std::to_string(merged.matched()) + ")\n" + peers.str();
    }
    if (lacked.empty()) {
      const ValidOperator v = valid_operator(op, "secdds_start_alice_" + std::to_string(n));
      if (!v.request.reply)
        lacked = "a valid operator got no reply: " + v.str();
      else if (v.request.reply->status() != msg::REPLY_ACCEPTED)
        lacked = "a valid operator's command was not accepted: " + v.request.reply->reason() + "\n" + v.str();
    }
    if (lacked.empty()) {
      converged_ = true;
      return;
    }
    starts_ += "--- start " + std::to_string(n) + ": " + lacked + services() + "\n";
    stop_services();
  }
}

// The streams written by asynchronous writers (large samples) arrive: under payload protection
// Fast DDS 2.9.1 could not decode them, so the governance signs their submessages instead.
TEST_F(SecureSystemTest, MapsAndBehavioursArriveUnderSecurity) {
  const Profile t = secure_profile(material().ours, "tests");
  // Made again once if a stream did not arrive (see ValidOperator: a new handshake).
  std::string first_attempt;
  for (int attempt = 1; attempt <= 2; ++attempt) {
    dds::Participant tests(t.dds, t.qos, t.time_scale(), "secdds_maps_" + std::to_string(attempt));
    PeerLog peers(tests);
    Latest<msg::BehaviourSet_PubSubType> behaviours(tests, dds::topic::kBehaviours,
                                                     [](const msg::BehaviourSet_& b) { return b.robot_id(); });
    Latest<msg::MapUpdate_PubSubType> robot_map(tests, dds::topic::kMapUpdates,
                                                [](const msg::MapUpdate_& m) { return m.source(); });
    Latest<msg::MapUpdate_PubSubType> merged(tests, dds::topic::kMergedMap, [](const msg::MapUpdate_&) { return "m"; });
    const bool all = wait_until([&] { return behaviours.has("robot_1") && robot_map.has("robot_1") && merged.has("m"); },
                                kEventDeadline);
    const std::string seen = "behaviours " + std::string(behaviours.has("robot_1") ? "arrived" : "missing") +
                             " (readers matched " + std::to_string(behaviours.matched()) + "), map updates " +
                             (robot_map.has("robot_1") ? "arrived" : "missing") + " (" +
                             std::to_string(robot_map.matched()) + "), merged map " +
                             (merged.has("m") ? "arrived" : "missing") + " (" + std::to_string(merged.matched()) + ")\n" +
                             peers.str();
    if (all) {
      SUCCEED() << (first_attempt.empty() ? "" : "second participant; the first: " + first_attempt);
      return;
    }
    if (attempt == 2) FAIL() << "twice a stream did not arrive; first: " << first_attempt << "second: " << seen << services();
    first_attempt = seen;
  }
}

TEST_F(SecureSystemTest, AnOperatorCannotWriteVelocityOrControllerCommandsButItsCommandsWorkThroughTheBridge) {
  const Profile op = secure_profile(material().ours, "operator_alice");
  dds::Participant alice(op.dds, op.qos, op.time_scale(), "secdds_alice");
  EXPECT_THROW(dds::Writer<msg::VelocityCommand_PubSubType>(alice, dds::topic::kCmdVel), std::runtime_error);
  EXPECT_THROW(dds::Writer<msg::JoystickCommand_PubSubType>(alice, dds::topic::kRobotJoystick), std::runtime_error);
  EXPECT_THROW(dds::Writer<msg::EmergencyStop_PubSubType>(alice, dds::topic::kRobotEstop), std::runtime_error);
  EXPECT_THROW(dds::Writer<msg::CommandReply_PubSubType>(alice, dds::topic::kOpReplies), std::runtime_error);
  // Ground truth is for the trials and the tests only.
  EXPECT_THROW(dds::Reader<msg::GroundTruthRobot_PubSubType>(alice, dds::topic::kTruthRobots), std::runtime_error);
  // Control: the operator's own topics, and through the bridge a command the controller applies.
  EXPECT_NO_THROW(dds::Writer<msg::JoystickCommand_PubSubType>(alice, dds::topic::kOpJoystick));
  const ValidOperator v = valid_operator(op, "secdds_alice_op");
  ASSERT_TRUE(v.request.reply) << "no reply through the bridge: " << v.str() << services();
  EXPECT_EQ(v.request.reply->status(), msg::REPLY_ACCEPTED) << v.request.reply->reason();
  // The tests identity may read ground truth (control of the refusal above).
  const Profile t = secure_profile(material().ours, "tests");
  dds::Participant tests(t.dds, t.qos, t.time_scale(), "secdds_tests");
  EXPECT_NO_THROW(dds::Reader<msg::GroundTruthRobot_PubSubType>(tests, dds::topic::kTruthRobots));
}

// A participant whose own material is complete but that the system must not let in: it reads
// the world (durable, so it would get it at once) and asks the bridge for a mode change. Once a
// valid operator, created after it, got both, it must still have neither.
void SecureSystemTest::expect_refused(const Profile& intruder_profile, const std::string& what) {
  dds::Participant intruder(intruder_profile.dds, intruder_profile.qos, intruder_profile.time_scale(), "secdds_" + what);
  PeerLog intruder_peers(intruder);
  Latest<msg::WorldInfo_PubSubType> world(intruder, dds::topic::kWorldInfo, [](const msg::WorldInfo_&) { return "w"; });
  std::atomic<int> matched{0};
  dds::Writer<msg::ModeCommand_PubSubType>::Options wo;
  wo.on_matched = [&](int n) { matched = n; };
  dds::Writer<msg::ModeCommand_PubSubType> mode(intruder, dds::topic::kOpMode, wo);

  const Profile op = secure_profile(material().ours, "operator_alice");
  const ValidOperator alice = valid_operator(op, "secdds_alice_control");
  ASSERT_TRUE(alice.request.reply) << "control: a valid operator got no reply: " << alice.str() << intruder_peers.str()
                                   << services();
  // The world is durable: a reader made now gets it at once.
  Latest<msg::WorldInfo_PubSubType> alice_world(*alice.participant, dds::topic::kWorldInfo,
                                                [](const msg::WorldInfo_&) { return "w"; });
  ASSERT_TRUE(wait_until([&] { return alice_world.has("w"); }, kEventDeadline))
      << "control: no world for alice (world reader matched " << alice_world.matched() << ")\n"
      << alice.str() << services();
  EXPECT_FALSE(world.has("w")) << what << ": received the sim's world";
  EXPECT_EQ(matched.load(), 0) << what << ": its operator writer matched the bridge";
}

TEST_F(SecureSystemTest, ACertificateFromAnotherCaIsRefused) {
  expect_refused(secure_profile(material().rogue, "operator_alice"), "another CA's operator_alice");
}


TEST_F(SecureSystemTest, AnExpiredCertificateIsRefused) {
  const Profile expired = secure_profile(material().ours, "operator_expired");
  EXPECT_THROW(dds::Participant(expired.dds, expired.qos, expired.time_scale(), "secdds_expired"), std::runtime_error);
  // Control: the same steps with a valid certificate succeed.
  const Profile valid = secure_profile(material().ours, "operator_alice");
  EXPECT_NO_THROW(dds::Participant(valid.dds, valid.qos, valid.time_scale(), "secdds_valid"));
}

// Whether mallory, with the kit she kept from before her revocation, gets the world from a
// sim that uses `system` (its CA, CRL and permissions). Where she must be refused, she has had
// her chance once a tests participant of `system`, made after her, got the world and 20 clock
// samples, and 2 s more. Where she may join (the control), her world is waited for as an event;
// an attempt in which her participant, or the tests one, got nothing is made again once, with a
// new sim and new participants (new handshakes on both sides: the Fast DDS 2.9.1 stall of
// docs/security.md can leave the sim's side unpaired with peers it authenticated, so new
// participants alone are not enough, as a CI run showed). `why` gets what each saw.
bool revoked_kit_reaches_sim(const fs::path& system, bool may_join, std::string& why) {
  std::vector<std::string> args{"--profile", "secure"};
  for (const auto& a : secure_set(system, "sim")) args.push_back(a);
  const Profile kit = secure_profile(material().revoked_kit, "operator_mallory");
  const Profile t = secure_profile(system, "tests");
  for (int attempt = 1; attempt <= 2; ++attempt) {
    const std::string n = std::to_string(attempt);
    Process sim(std::string("secdds_crl_sim") + (may_join ? "_old_crl_" : "_") + n, "usar_sim", args);
    dds::Participant mallory(kit.dds, kit.qos, kit.time_scale(), "secdds_mallory_kit_" + n);
    PeerLog her_peers(mallory);
    Latest<msg::WorldInfo_PubSubType> her_world(mallory, dds::topic::kWorldInfo, [](const msg::WorldInfo_&) { return "w"; });
    dds::Participant tests(t.dds, t.qos, t.time_scale(), "secdds_crl_tests_" + n);
    PeerLog tests_peers(tests);
    Latest<msg::WorldInfo_PubSubType> world(tests, dds::topic::kWorldInfo, [](const msg::WorldInfo_&) { return "w"; });
    Latest<msg::SimClock_PubSubType> clock(tests, dds::topic::kClock, [](const msg::SimClock_&) { return "c"; });
    const bool tests_got_it = wait_until([&] { return world.has("w") && clock.count("c") >= 20; }, 2 * kEventDeadline);
    if (may_join)
      wait_until([&] { return her_world.has("w"); }, kEventDeadline);
    else if (tests_got_it)
      wait_until([&] { return her_world.has("w"); }, 2s);  // bounded: she usually has it by now when she may
    if (her_world.has("w")) return true;
    why += "attempt " + n + ": the tests identity " + (tests_got_it ? "got" : "did not get") +
           " the world and 20 clock samples; she got no world\n" + her_peers.str() + tests_peers.str();
    if (!may_join && tests_got_it) return false;  // she had her chance
    why += "its sim:\n" + sim.output();
  }
  return false;
}

TEST(Revocation, ARevokedCertificateIsRefusedByTheCrlEvenWithTheOldPermissions) {
  // With the re-signed permissions she cannot even join: her grant is gone.
  const Profile now = secure_profile(material().ours, "operator_mallory");
  EXPECT_THROW(dds::Participant(now.dds, now.qos, now.time_scale(), "secdds_mallory_now"), std::runtime_error);
  // With the kit she kept her participant starts: the system's CRL refuses her ...
  std::string refused;
  EXPECT_FALSE(revoked_kit_reaches_sim(material().ours, false, refused)) << "a revoked certificate was accepted";
  EXPECT_NE(refused.find("the tests identity got the world"), std::string::npos)
      << "the refusal was not shown: the tests identity never got the world\n" << refused;
  // ... and the CRL is what does it (control): the same system with the CRL from before lets her in.
  std::string control;
  EXPECT_TRUE(revoked_kit_reaches_sim(material().ours_old_crl, true, control))
      << "control: the kit was refused without the CRL\n" << control;
}

// Every UDP datagram to this host's ports of DDS domain `domain` (a raw socket sees a copy of
// each, loopback included; other domains, other engineers' tests, are left out), in the
// background, until stopped.
class UdpCapture {
 public:
  explicit UdpCapture(int domain)
      : fd_(::socket(AF_INET, SOCK_RAW, IPPROTO_UDP)),
        first_port_(rtps::domain_ports(domain).first),
        last_port_(rtps::domain_ports(domain).last) {
    if (fd_ < 0) return;
    timeval tv{0, 100000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    thread_ = std::thread([this] {
      std::vector<char> buf(70000);
      while (!stop_) {
        const ssize_t n = ::recv(fd_, buf.data(), buf.size(), 0);
        if (n <= 0) {
          ++idle_;  // the socket's queue is empty
          continue;
        }
        const std::size_t ip_header = 4u * (static_cast<unsigned char>(buf[0]) & 0x0fu);
        if (static_cast<std::size_t>(n) < ip_header + 8) continue;
        const int port = (static_cast<unsigned char>(buf[ip_header + 2]) << 8) | static_cast<unsigned char>(buf[ip_header + 3]);
        if (port < first_port_ || port > last_port_) continue;
        std::lock_guard<std::mutex> l(mutex_);
        bytes_.append(buf.data(), static_cast<std::size_t>(n));
      }
    });
  }
  ~UdpCapture() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return fd_ >= 0; }
  /// Returns once every datagram queued before the call was read: it sends itself a marker
  /// datagram (to the domain's last port, which no participant of a test uses) and waits
  /// until the capture holds it; the socket's queue is in order.
  void drain() const {
    const std::string marker = "usar-capture-marker-" + std::to_string(++markers_);
    const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<std::uint16_t>(last_port_));
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::sendto(s, marker.data(), marker.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    ::close(s);
    wait_until([&] { return contains(marker); }, kEventDeadline);
  }
  bool contains(const std::string& s) const {
    std::lock_guard<std::mutex> l(mutex_);
    return bytes_.find(s) != std::string::npos;
  }
  std::string around(const std::string& s) const {
    std::lock_guard<std::mutex> l(mutex_);
    const auto at = bytes_.find(s);
    if (at == std::string::npos) return {};
    std::string out = bytes_.substr(at < 200 ? 0 : at - 200, 400);
    for (auto& c : out)
      if (c < 32 || c > 126) c = '.';
    return out;
  }
  std::size_t size() const {
    std::lock_guard<std::mutex> l(mutex_);
    return bytes_.size();
  }

 private:
  int fd_;
  int first_port_, last_port_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> idle_{0};
  mutable std::atomic<int> markers_{0};
  std::thread thread_;
  mutable std::mutex mutex_;
  std::string bytes_;
};

// The test writes a behaviour command whose behaviour name is a canary to the bridge (another
// process, so the sample crosses UDP) and waits for the bridge's reply to it.
void capture_operator_command(bool secure, bool& canary_on_wire, bool& topic_name_on_wire, bool& replied) {
  UdpCapture cap(testing::test_domain());
  ASSERT_TRUE(cap.ok()) << "a raw socket needs root (CAP_NET_RAW): " << std::strerror(errno);
  std::vector<std::string> args = service_args(secure, "bridge");
  for (const auto& o : testing::port_overrides()) args.push_back(o);
  Process bridge(secure ? "secdds_cap_bridge_secure" : "secdds_cap_bridge_plain", "usar_bridge", args);
  const Profile p = secure ? secure_profile(material().ours, "operator_alice") : load_profile("default");
  dds::Participant op(p.dds, p.qos, p.time_scale(), "secdds_capture_op");
  dds::Writer<msg::BehaviourCommand_PubSubType> behaviour(op, dds::topic::kOpBehaviour);
  All<msg::CommandReply_PubSubType> replies(op, dds::topic::kOpReplies);
  const std::string canary = "CANARY-behaviour-7f3a9c";
  const auto r = testing::request(replies, [&](const std::string& id) {
    msg::BehaviourCommand_ b;
    b.command_id(id);
    b.operator_id("alice");
    b.robot_id("robot_1");
    b.action(msg::BEHAVIOUR_SWITCH);
    b.behaviour(canary);
    behaviour.write(b);
  });
  replied = r.has_value();
  cap.drain();  // the command and its reply were sent before the reply arrived
  canary_on_wire = cap.contains(canary);
  // Discovery names the type (the topic names also travel in the permissions document of the
  // authentication handshake, which DDS Security sends in clear: docs/security.md).
  topic_name_on_wire = cap.contains("dds_::BehaviourCommand_");
  if (secure && topic_name_on_wire) ADD_FAILURE() << "around the type name: " << cap.around("dds_::BehaviourCommand_");
}

TEST(SecureCapture, AnEncryptedTopicCarriesNoPlaintextWhileAPlainOneDoes) {
  bool secure_leak = true, secure_name = true, secure_replied = false;
  bool plain_leak = false, plain_name = false, plain_replied = false;
  capture_operator_command(true, secure_leak, secure_name, secure_replied);
  capture_operator_command(false, plain_leak, plain_name, plain_replied);
  ASSERT_TRUE(secure_replied) << "secure: the bridge did not answer the canary command";
  ASSERT_TRUE(plain_replied) << "plain: the bridge did not answer the canary command";
  EXPECT_FALSE(secure_leak) << "secure: the canary crossed UDP in plaintext";
  EXPECT_TRUE(plain_leak) << "control: the canary was not seen in the plain capture";
  // Discovery is encrypted too: no type names on the wire.
  EXPECT_FALSE(secure_name) << "secure: a type name crossed UDP in plaintext";
  EXPECT_TRUE(plain_name) << "control: the type name was not seen in the plain capture";
}

}  // namespace
}  // namespace usar
