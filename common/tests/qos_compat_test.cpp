// Both ends of every stream agree: for every topic of the table, in both clock modes, the QoS a
// dds::Writer and a dds::Reader get from the table (its role, and in lockstep what the stream
// needs there: TopicInfo::lockstep) are compatible by the DDS rules. No processes: the QoS are
// computed as the endpoints compute them. (A transient-local reader against a volatile writer
// once never matched, and every decision waited for the 2 s lockstep timeout.)
#include <gtest/gtest.h>

#include <string>

#include "common/dds/qos.h"
#include "common/dds/topics.h"

namespace usar::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;

/// The role sets the profiles use: the defaults, and config/lockstep.yaml's changes (reliable
/// sensor frames, no piggybacked heartbeats on the per-tick streams).
std::vector<std::pair<std::string, QosRoles>> role_sets() {
  QosRoles lockstep;
  lockstep.sensor.reliability = Reliability::kReliable;
  lockstep.sensor.heartbeat_piggyback = false;
  lockstep.command.heartbeat_piggyback = false;
  lockstep.state.heartbeat_piggyback = false;
  lockstep.state.history_depth = 100;  // the trials' qos.state.history
  return {{"default roles", QosRoles{}}, {"lockstep roles", lockstep}};
}

std::vector<TimeScale> clock_modes() { return {TimeScale{false, 1.0}, TimeScale{false, 4.0}, TimeScale{true, 1.0}}; }

std::string mode_name(const TimeScale& s) {
  return s.lockstep ? "lockstep" : "real time x" + std::to_string(static_cast<int>(s.speed));
}

TEST(QosCompatibility, EveryTopicsWriterAndReaderMatchInBothClockModes) {
  HeartbeatConfig hb;
  hb.period_s = 0.05;
  int checked = 0;
  for (const auto& [set, roles] : role_sets()) {
    for (const TimeScale& scale : clock_modes()) {
      for (const TopicInfo& t : kTopics) {
        const QosRole role = endpoint_role(t, roles.get(t.role), scale.lockstep);
        const fdds::DataWriterQos w = writer_qos(role, scale, hb);
        const fdds::DataReaderQos r = reader_qos(role, scale);
        EXPECT_EQ(incompatibility(w, r), "") << t.name << ", " << set << ", " << mode_name(scale);
        // A reader that does not act on a missed deadline requests none (reader_role) and matches too.
        EXPECT_EQ(incompatibility(w, reader_qos(reader_role(role, false), scale)), "")
            << t.name << " (reader without a deadline), " << set << ", " << mode_name(scale);
        // Fast DDS refuses an endpoint whose history is deeper than its per-instance limit.
        EXPECT_GE(w.resource_limits().max_samples_per_instance, w.history().depth) << t.name;
        EXPECT_GE(r.resource_limits().max_samples_per_instance, r.history().depth) << t.name;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, static_cast<int>(2 * 3 * std::size(kTopics)));
}

// In lockstep, a stream the table marks gets what it needs at both ends; in real time its role.
TEST(QosCompatibility, LockstepStreamsAreDurableWithTheirHistoryAtBothEndsOnlyInLockstep) {
  const QosRoles roles;
  int lockstep_streams = 0;
  for (const TopicInfo& t : kTopics) {
    const QosRole& base = roles.get(t.role);
    const QosRole rt = endpoint_role(t, base, false);
    EXPECT_EQ(rt.durability, base.durability) << t.name;
    EXPECT_EQ(rt.history_depth, base.history_depth) << t.name;
    const QosRole ls = endpoint_role(t, base, true);
    if (!t.lockstep.any()) {
      EXPECT_EQ(ls.durability, base.durability) << t.name;
      EXPECT_EQ(ls.history_depth, base.history_depth) << t.name;
      continue;
    }
    ++lockstep_streams;
    const auto w = writer_qos(ls, TimeScale{true, 1.0});
    const auto r = reader_qos(ls, TimeScale{true, 1.0});
    if (t.lockstep.durable) {
      EXPECT_EQ(w.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS) << t.name;
      EXPECT_EQ(r.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS) << t.name;
    }
    EXPECT_GE(w.history().depth, t.lockstep.history) << t.name;
    EXPECT_GE(r.history().depth, t.lockstep.history) << t.name;
  }
  EXPECT_GE(lockstep_streams, 4) << "ground truth, map updates, victim candidates, the victim registry";
  const TopicInfo* candidates = find_topic(topic::kVictimCandidates);
  ASSERT_NE(candidates, nullptr);
  EXPECT_TRUE(candidates->lockstep.durable);
  EXPECT_EQ(candidates->lockstep.history, 32) << "the bridge builds the registry from every batch";
}

// Only a reader that acts on a missed deadline requests one: the others (the intervention
// service's and the bridge's readers of every robot's frames and commands) are spared Fast DDS's
// per-sample scan of every instance; everything else of the role is kept.
TEST(QosCompatibility, OnlyAReaderThatWatchesTheDeadlineRequestsIt) {
  const QosRoles roles;
  const TimeScale rt{false, 1.0};
  for (const QosRole& role : {roles.sensor, roles.command}) {
    ASSERT_GT(role.deadline_s, 0.0) << "the sensor and command roles have deadlines (config/base.yaml)";
    const QosRole watched = reader_role(role, true);
    EXPECT_EQ(watched.deadline_s, role.deadline_s);
    EXPECT_EQ(reader_qos(watched, rt).deadline().period, reader_qos(role, rt).deadline().period);
    const QosRole unwatched = reader_role(role, false);
    EXPECT_EQ(unwatched.deadline_s, 0.0);
    EXPECT_EQ(reader_qos(unwatched, rt).deadline().period, eprosima::fastrtps::c_TimeInfinite);
    EXPECT_EQ(unwatched.reliability, role.reliability);
    EXPECT_EQ(unwatched.durability, role.durability);
    EXPECT_EQ(unwatched.history_depth, role.history_depth);
    // The control case: a writer that offers no deadline does not satisfy a watching reader.
    QosRole no_deadline = role;
    no_deadline.deadline_s = 0.0;
    EXPECT_NE(incompatibility(writer_qos(no_deadline, rt), reader_qos(watched, rt)).find("deadline"), std::string::npos);
    EXPECT_EQ(incompatibility(writer_qos(no_deadline, rt), reader_qos(unwatched, rt)), "");
  }
}

// An explicit role (tests) still gets the stream's lockstep needs on top.
TEST(QosCompatibility, AReplacedRoleKeepsTheStreamsLockstepNeeds) {
  const TopicInfo* truth = find_topic(topic::kTruthRobots);
  ASSERT_NE(truth, nullptr);
  QosRole deep;
  deep.history_depth = 5000;
  const QosRole ls = endpoint_role(*truth, deep, true);
  EXPECT_EQ(ls.durability, Durability::kTransientLocal);
  EXPECT_EQ(ls.history_depth, 5000) << "a deeper role stays deeper";
  QosRole shallow;
  shallow.history_depth = 100;  // the trial layer's qos.state.history
  EXPECT_EQ(endpoint_role(*truth, shallow, true).history_depth, truth->lockstep.history);
  EXPECT_EQ(static_cast<std::uint64_t>(truth->lockstep.history), lockstep_qos::kTruthLagTicks)
      << "a reader waits for a late robot as long as the writer keeps its samples";
}

// A liveliness lease is wall time, which a lockstep hold stretches: in lockstep no role has one
// (a peer that is gone is one whose writer is unmatched); in real time the role's lease stands.
TEST(QosCompatibility, InLockstepNoLivelinessLeaseInRealTimeTheRoles) {
  QosRole state;
  state.liveliness = Liveliness::kManualByTopic;
  state.lease_s = 1.0;
  const TopicInfo* status = find_topic(topic::kStatus);
  ASSERT_NE(status, nullptr);
  EXPECT_DOUBLE_EQ(endpoint_role(*status, state, false).lease_s, 1.0);
  const QosRole ls = endpoint_role(*status, state, true);
  EXPECT_DOUBLE_EQ(ls.lease_s, 0.0);
  EXPECT_EQ(writer_qos(ls, TimeScale{true, 1.0}).liveliness().lease_duration, eprosima::fastrtps::c_TimeInfinite);
}

// The rules themselves: each incompatibility DDS knows is named.
TEST(QosCompatibility, TheRulesNameWhatDoesNotMatch) {
  const TimeScale rt{false, 1.0};
  QosRole durable;
  durable.durability = Durability::kTransientLocal;
  QosRole plain;  // reliable, volatile
  EXPECT_EQ(incompatibility(writer_qos(durable, rt), reader_qos(plain, rt)), "") << "a durable writer serves any reader";
  EXPECT_NE(incompatibility(writer_qos(plain, rt), reader_qos(durable, rt)).find("durability"), std::string::npos)
      << "the bug that made every lockstep decision wait 2 s";
  QosRole best_effort;
  best_effort.reliability = Reliability::kBestEffort;
  EXPECT_EQ(incompatibility(writer_qos(plain, rt), reader_qos(best_effort, rt)), "");
  EXPECT_NE(incompatibility(writer_qos(best_effort, rt), reader_qos(plain, rt)).find("reliability"), std::string::npos);
  QosRole slow = plain, fast = plain;
  slow.deadline_s = 1.0;
  fast.deadline_s = 0.1;
  EXPECT_EQ(incompatibility(writer_qos(fast, rt), reader_qos(slow, rt)), "");
  EXPECT_NE(incompatibility(writer_qos(slow, rt), reader_qos(fast, rt)).find("deadline"), std::string::npos);
  QosRole manual = plain, automatic = plain;
  manual.liveliness = Liveliness::kManualByTopic;
  manual.lease_s = 1.0;
  automatic.lease_s = 2.0;
  EXPECT_EQ(incompatibility(writer_qos(manual, rt), reader_qos(automatic, rt)), "");
  EXPECT_NE(incompatibility(writer_qos(automatic, rt), reader_qos(manual, rt)).find("liveliness"), std::string::npos);
  auto exclusive = reader_qos(plain, rt);
  exclusive.ownership().kind = fdds::EXCLUSIVE_OWNERSHIP_QOS;
  EXPECT_NE(incompatibility(writer_qos(plain, rt), exclusive).find("ownership"), std::string::npos);
}

}  // namespace
}  // namespace usar::dds
