// A lockstep stream's QoS comes from the topic table at both ends: a writer and a reader created
// through it match, and a reader that joins after samples went out still gets them (durable in
// lockstep); in real time the same stream keeps its role.
#include <gtest/gtest.h>
#include <usar_idl/victimsPubSubTypes.h>

#include <chrono>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <vector>

#include "common/dds/endpoint.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"

namespace usar::dds {
namespace {

namespace msg = usar_msgs::msg::dds_;
namespace fdds = eprosima::fastdds::dds;

DdsConfig lockstep_test_dds() {
  DdsConfig d;
  const char* env = std::getenv("USAR_DOMAIN");
  d.domain = env ? std::atoi(env) : 151;
  return d;
}

template <class F>
bool within(std::chrono::milliseconds limit, F f) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!f()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

TEST(LockstepStreams, WriterAndReaderFromTheTableMatchAndALateReaderGetsWhatWentOutBeforeIt) {
  const TimeScale lockstep{true, 1.0};
  Participant pub(lockstep_test_dds(), QosRoles{}, lockstep, "dds_test_lockstep_pub");
  Participant sub(lockstep_test_dds(), QosRoles{}, lockstep, "dds_test_lockstep_sub");
  Writer<msg::VictimCandidates_PubSubType> w(pub, topic::kVictimCandidates);
  msg::VictimCandidates_ c;
  c.robot_id("robot_1");
  for (std::uint64_t k = 1; k <= 10; ++k) {  // before any reader exists
    c.tick(k);
    ASSERT_TRUE(w.write(c));
  }
  std::mutex m;
  std::vector<std::uint64_t> ticks;
  Reader<msg::VictimCandidates_PubSubType>::Options o;
  o.on_sample = [&](const msg::VictimCandidates_& s, const auto&) {
    std::lock_guard<std::mutex> l(m);
    ticks.push_back(s.tick());
  };
  Reader<msg::VictimCandidates_PubSubType> r(sub, topic::kVictimCandidates, o);
  ASSERT_TRUE(within(std::chrono::seconds(10), [&] { return w.matched() == 1 && r.matched() == 1; }))
      << "the writer and the reader of a lockstep stream did not match";
  ASSERT_TRUE(within(std::chrono::seconds(10), [&] {
    std::lock_guard<std::mutex> l(m);
    return ticks.size() == 10;
  })) << "a late reader did not get the writer's history";
  {
    std::lock_guard<std::mutex> l(m);
    EXPECT_EQ(ticks, (std::vector<std::uint64_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
  }
  // Both ends as created: durable, with the table's history, and compatible.
  const fdds::DataWriterQos& wq = w.native()->get_qos();
  const fdds::DataReaderQos& rq = r.native()->get_qos();
  EXPECT_EQ(wq.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(rq.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_GE(wq.history().depth, lockstep_qos::kCandidates.history);
  EXPECT_GE(rq.history().depth, lockstep_qos::kCandidates.history);
  EXPECT_EQ(incompatibility(wq, rq), "");
}

TEST(LockstepStreams, InRealTimeTheSameStreamKeepsItsRole) {
  Participant p(lockstep_test_dds(), QosRoles{}, TimeScale{false, 1.0}, "dds_test_lockstep_rt");
  Writer<msg::VictimCandidates_PubSubType> w(p, topic::kVictimCandidates);
  Reader<msg::VictimCandidates_PubSubType> r(p, topic::kVictimCandidates);
  EXPECT_EQ(w.native()->get_qos().durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(r.native()->get_qos().durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(r.native()->get_qos().history().depth, QosRoles{}.state.history_depth);
  EXPECT_TRUE(within(std::chrono::seconds(10), [&] { return w.matched() == 1 && r.matched() == 1; }));
}

}  // namespace
}  // namespace usar::dds
