// The DDS layer against real Fast DDS on this test's isolated domain.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <malloc.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/mapPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>
#include <usar_idl/sensorsPubSubTypes.h>
#include <usar_idl/victimsPubSubTypes.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <cstdlib>
#include <mutex>
#include <set>
#include <thread>

#include "common/core/rtps_ports.h"
#include "common/dds/cdr_only.h"
#include "common/dds/endpoint.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"
#include "tests/support/process.h"

namespace usar::dds {
namespace {

namespace msg = usar_msgs::msg::dds_;

DdsConfig test_dds() {
  DdsConfig d;
  d.domain = usar::testing::test_domain();  // the test's domain, as every test's (USAR_DOMAIN)
  return d;
}

// A command written after the samples a test checks: once a reader has it, everything the
// writer sent it before has come (one reliable writer, in order).
constexpr std::uint64_t kSentinelTick = 999;
msg::VelocityCommand_ sentinel(const std::string& robot) {
  msg::VelocityCommand_ c;
  c.robot_id(robot);
  c.tick(kSentinelTick);
  return c;
}

bool eventually(const std::function<bool()>& f, int ms = 5000) {
  for (int i = 0; i < ms / 10; ++i) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return f();
}

TEST(Topics, NamesAreUniqueAndFollowRos2Conventions) {
  std::set<std::string_view> names;
  for (const auto& t : kTopics) {
    EXPECT_TRUE(names.insert(t.name).second) << t.name;
    EXPECT_EQ(t.name.substr(0, 3), "rt/") << t.name;
    EXPECT_NE(t.type.find("::msg::dds_::"), std::string_view::npos) << t.type;
    EXPECT_EQ(t.type.back(), '_') << t.type;
  }
}

TEST(Topics, PerRobotPatternsExpandAndMatch) {
  EXPECT_EQ(per_robot(topic::kRosScan, "robot_1"), "rt/robot_1/scan");
  ASSERT_NE(find_topic("rt/robot_12/cmd_vel"), nullptr);
  EXPECT_EQ(find_topic("rt/robot_12/cmd_vel")->type, type::kRosTwist);
  EXPECT_EQ(find_topic("rt/robot 1/scan"), nullptr);
  EXPECT_EQ(find_topic("rt/usar/nonexistent"), nullptr);
}

TEST(Topics, TableTypesMatchTheGeneratedTypeNames) {
  EXPECT_EQ(msg::RobotStatus_PubSubType().getName(), std::string(type::kRobotStatus));
  EXPECT_EQ(msg::SensorFrame_PubSubType().getName(), std::string(type::kSensorFrame));
  EXPECT_EQ(msg::VelocityCommand_PubSubType().getName(), std::string(type::kVelocityCommand));
}

TEST(Qos, RolesMapToExplicitFastDdsSettings) {
  QosRoles roles;
  const TimeScale rt{false, 2.0};
  const auto sensor_w = writer_qos(roles.sensor, rt);
  const auto sensor_r = reader_qos(roles.sensor, rt);
  EXPECT_EQ(sensor_w.reliability().kind, eprosima::fastdds::dds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(sensor_r.reliability().kind, eprosima::fastdds::dds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(sensor_w.durability().kind, eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(sensor_r.history().kind, eprosima::fastdds::dds::KEEP_LAST_HISTORY_QOS);
  EXPECT_NEAR(sensor_r.deadline().period.to_ns() * 1e-9, 0.15, 1e-9) << "0.3 s of sim time at 2x speed";
  const auto alert = writer_qos(roles.alert, rt);
  EXPECT_EQ(alert.reliability().kind, eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(alert.durability().kind, eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  const auto state = writer_qos(roles.state, rt);
  EXPECT_EQ(state.liveliness().kind, eprosima::fastdds::dds::MANUAL_BY_TOPIC_LIVELINESS_QOS);
  EXPECT_NEAR(state.liveliness().lease_duration.to_ns() * 1e-9, 1.0, 1e-9);
  EXPECT_EQ(wall_deadline(0.3, TimeScale{true, 1.0}), 0.0) << "no wall-clock deadlines in lockstep";
  EXPECT_EQ(state.resource_limits().max_instances, 0)
      << "unlimited (0): Fast DDS's default of 10 instances would cap keyed topics at ten robots";
  // No data-sharing delivery (its interprocess mutexes abort a peer of a killed process).
  for (const QosRole* role : {&roles.sensor, &roles.state, &roles.alert, &roles.command}) {
    EXPECT_EQ(writer_qos(*role, rt).data_sharing().kind(), eprosima::fastdds::dds::OFF);
    EXPECT_EQ(reader_qos(*role, rt).data_sharing().kind(), eprosima::fastdds::dds::OFF);
  }
}

TEST(Qos, HeartbeatSettingsReachReliableWriters) {
  QosRoles roles;
  const auto fast_dds_default = writer_qos(roles.state, TimeScale{});
  EXPECT_FALSE(fast_dds_default.reliable_writer_qos().disable_heartbeat_piggyback);
  EXPECT_NEAR(fast_dds_default.reliable_writer_qos().times.heartbeatPeriod.to_ns() * 1e-9, 3.0, 1e-9);
  HeartbeatConfig hb;
  hb.period_s = 0.05;
  QosRole state = roles.state;
  state.heartbeat_piggyback = false;
  const auto lean = writer_qos(state, TimeScale{true, 1.0}, hb);
  EXPECT_TRUE(lean.reliable_writer_qos().disable_heartbeat_piggyback);
  EXPECT_NEAR(lean.reliable_writer_qos().times.heartbeatPeriod.to_ns() * 1e-9, 0.05, 1e-9);
}

TEST(Endpoints, WithoutPiggybackHeartbeatsEverySampleArrivesAndIsAcknowledged) {
  DdsConfig dds = test_dds();
  dds.heartbeat.period_s = 0.05;
  Participant pub(dds, QosRoles{}, TimeScale{}, "dds_test_hb_pub");
  Participant sub(dds, QosRoles{}, TimeScale{}, "dds_test_hb_sub");
  QosRole role;  // reliable, keep last 1000: nothing may be overwritten before it is read
  role.history_depth = 1000;
  role.heartbeat_piggyback = false;
  std::mutex m;
  std::vector<std::uint64_t> ticks;
  Reader<msg::RobotStatus_PubSubType>::Options o;
  o.role = role;
  o.on_sample = [&](const msg::RobotStatus_& s, const auto&) {
    std::lock_guard<std::mutex> l(m);
    ticks.push_back(s.tick());
  };
  Reader<msg::RobotStatus_PubSubType> r(sub, topic::kStatus, o);
  Writer<msg::RobotStatus_PubSubType>::Options wo;
  wo.role = role;
  Writer<msg::RobotStatus_PubSubType> w(pub, topic::kStatus, wo);
  ASSERT_TRUE(eventually([&] { return w.matched() == 1; }));
  msg::RobotStatus_ s;
  s.robot_id("robot_1");
  for (std::uint64_t k = 1; k <= 500; ++k) {
    s.tick(k);
    ASSERT_TRUE(w.write(s));
  }
  // Acknowledged through the periodic heartbeat alone (each period is 50 ms).
  EXPECT_EQ(w.native()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0)),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> l(m);
    return ticks.size() == 500;
  }));
  std::lock_guard<std::mutex> l(m);
  for (std::size_t i = 0; i < ticks.size(); ++i) EXPECT_EQ(ticks[i], i + 1);
}

TEST(Endpoints, AKeyedTopicCarriesHundredsOfInstances) {
  Participant pub(test_dds(), QosRoles{}, TimeScale{}, "dds_test_many_pub");
  Participant sub(test_dds(), QosRoles{}, TimeScale{}, "dds_test_many_sub");
  std::mutex m;
  std::set<std::string> seen;
  Reader<msg::RobotStatus_PubSubType>::Options o;
  o.on_sample = [&](const msg::RobotStatus_& s, const auto&) {
    std::lock_guard<std::mutex> l(m);
    seen.insert(s.robot_id());
  };
  Reader<msg::RobotStatus_PubSubType> reader(sub, topic::kStatus, o);
  Writer<msg::RobotStatus_PubSubType> writer(pub, topic::kStatus);
  ASSERT_TRUE(eventually([&] { return writer.matched() == 1; }));
  for (int i = 0; i < 300; ++i) {
    msg::RobotStatus_ s;
    s.robot_id("robot_" + std::to_string(i));
    ASSERT_TRUE(writer.write(s)) << i;
  }
  EXPECT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> l(m);
    return seen.size() == 300;
  })) << seen.size();
}

// Bytes the heap holds now (glibc: in use in the arenas plus mmapped chunks).
std::size_t heap_in_use() {
  const struct mallinfo2 mi = mallinfo2();
  return mi.uordblks + mi.hblkhd;
}

// Heap the map topic's writer and reader still hold for one large sample (a snapshot of
// `cells` cells) once 70 small updates of the same robot have pushed it out of both 64-deep
// histories; measured against the heap after the small updates alone.
std::size_t map_payload_kept_after_a_large_sample(const QosRoles& roles, const std::string& name) {
  Participant p(test_dds(), roles, TimeScale{}, name);
  std::mutex m;
  std::uint32_t last_seq = 0;
  Reader<msg::MapUpdate_PubSubType>::Options o;
  o.on_sample = [&](const msg::MapUpdate_& u, const auto&) {
    std::lock_guard<std::mutex> l(m);
    last_seq = u.seq();
  };
  Reader<msg::MapUpdate_PubSubType> reader(p, topic::kMapUpdates, o);
  Writer<msg::MapUpdate_PubSubType> writer(p, topic::kMapUpdates);
  EXPECT_TRUE(eventually([&] { return writer.matched() == 1; }));
  std::uint32_t seq = 0;
  auto send = [&](std::size_t cells) {
    msg::MapUpdate_ u;
    u.source("robot_1");
    u.seq(++seq);
    u.cells(std::vector<std::uint32_t>(cells, 7u));
    u.values(std::vector<std::int8_t>(cells, 50));
    EXPECT_TRUE(writer.write(u)) << seq;
    EXPECT_TRUE(eventually([&] {
      std::lock_guard<std::mutex> l(m);
      return last_seq == seq;
    })) << "update " << seq << " not received";
  };
  for (int i = 0; i < 70; ++i) send(10);
  const std::size_t before = heap_in_use();
  send(1'000'000);  // 5 MB of cells and values
  for (int i = 0; i < 70; ++i) send(10);
  const std::size_t after = heap_in_use();
  return after > before ? after - before : 0;
}

// The map role frees each payload with its sample (QosRole::payloads_on_demand), so a map
// snapshot, which grows with the map, leaves no buffer at its size behind once it is out of the
// histories. Control: the same with the pool other roles use keeps it.
TEST(Endpoints, AMapSnapshotsPayloadIsFreedOnceItLeavesTheHistories) {
  QosRoles on_demand;
  ASSERT_TRUE(on_demand.map.payloads_on_demand) << "the map role's default";
  EXPECT_EQ(writer_qos(on_demand.map, TimeScale{}).endpoint().history_memory_policy,
            eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE);
  EXPECT_EQ(writer_qos(on_demand.sensor, TimeScale{}).endpoint().history_memory_policy,
            eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE);
  const std::size_t kept = map_payload_kept_after_a_large_sample(on_demand, "dds_test_map_on_demand");
  EXPECT_LT(kept, 1'000'000u) << "bytes still held for a 5-MB snapshot that left the histories";

  QosRoles pooled;
  pooled.map.payloads_on_demand = false;
  const std::size_t kept_pooled = map_payload_kept_after_a_large_sample(pooled, "dds_test_map_pooled");
  EXPECT_GT(kept_pooled, 4'000'000u) << "control: a pool keeps the buffer at the snapshot's size";
  RecordProperty("kept_on_demand_bytes", static_cast<int>(kept));
  RecordProperty("kept_pooled_bytes", static_cast<int>(kept_pooled));
}

TEST(Participant, RefusesTopicsOutsideTheTableOrWithTheWrongType) {
  Participant p(test_dds(), QosRoles{}, TimeScale{}, "dds_test_refuse");
  EXPECT_THROW(p.topic<msg::RobotStatus_PubSubType>("rt/usar/undocumented"), std::runtime_error);
  EXPECT_THROW(p.topic<msg::RobotStatus_PubSubType>(topic::kCmdVel), std::runtime_error);
  EXPECT_NE(p.topic<msg::RobotStatus_PubSubType>(topic::kStatus), nullptr);
}

// A socket that does not share its port (no SO_REUSEADDR, like one the kernel gave another process
// as an ephemeral port) on the domain's discovery port leaves a participant deaf to multicast
// discovery, and Fast DDS says nothing: ours says so, naming the port (a CI run lost 20 s and two
// tests to one on domain 136's). Control: with the port free, no such line.
TEST(Participant, SaysWhenASocketThatDoesNotShareItHoldsItsDiscoveryPort) {
  const DdsConfig dds = test_dds();
  const int port = rtps::discovery_multicast_port(dds.domain);
  const std::string says = "its discovery port UDP " + std::to_string(port) + " is held by a socket that does not share it";
  ::testing::internal::CaptureStderr();
  { Participant p(dds, QosRoles{}, TimeScale{}, "dds_test_port_free"); }
  const std::string free_port = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(free_port.find(says), std::string::npos) << free_port;

  const int holder = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(holder, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_ANY);
  ASSERT_EQ(::bind(holder, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0) << std::strerror(errno);
  ::testing::internal::CaptureStderr();
  { Participant p(dds, QosRoles{}, TimeScale{}, "dds_test_port_held"); }
  const std::string held = ::testing::internal::GetCapturedStderr();
  ::close(holder);
  EXPECT_NE(held.find("participant 'dds_test_port_held' on domain " + std::to_string(dds.domain) + ": " + says),
            std::string::npos)
      << held;
}

// The CDR bytes of `m` as the generated type support encodes them.
template <class PubSubT>
std::string encoded(const typename PubSubT::type& m) {
  PubSubT t;
  void* p = const_cast<void*>(static_cast<const void*>(&m));
  eprosima::fastrtps::rtps::SerializedPayload_t payload(t.getSerializedSizeProvider(p)());
  EXPECT_TRUE(t.serialize(p, &payload));
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

TEST(RawCdr, DecodesLikeTheGeneratedTypeAndKeepsTheBytesItWasGiven) {
  msg::VelocityCommand_ c;
  c.robot_id("robot_7");
  c.tick(42);
  c.linear(0.25);
  c.angular(-0.5);
  const std::string bytes = encoded<msg::VelocityCommand_PubSubType>(c);
  RawCdr<msg::VelocityCommand_PubSubType> raw;
  EXPECT_EQ(std::string(raw.getName()), std::string(type::kVelocityCommand));
  EXPECT_EQ(raw.m_typeSize, msg::VelocityCommand_PubSubType().m_typeSize);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  WithCdr<msg::VelocityCommand_> got;
  ASSERT_TRUE(raw.deserialize(&payload, &got));
  EXPECT_EQ(got.cdr, bytes);
  EXPECT_EQ(got.robot_id(), "robot_7");
  EXPECT_EQ(got.tick(), 42u);
  EXPECT_DOUBLE_EQ(got.angular(), -0.5);
  // It encodes a plain sample and its own the same way, and computes the same key.
  EXPECT_EQ(encoded<RawCdr<msg::VelocityCommand_PubSubType>>(got), bytes);
  eprosima::fastrtps::rtps::InstanceHandle_t a, b;
  ASSERT_TRUE(raw.getKey(&c, &a));
  ASSERT_TRUE(msg::VelocityCommand_PubSubType().getKey(&c, &b));
  EXPECT_EQ(a, b);
  // A truncated payload is refused, not read past its end.
  payload.length = 6;
  EXPECT_FALSE(raw.deserialize(&payload, &got));
}

// The bridge's pass-through readers (sensor frames, sim robot states): the bytes as received and
// nothing decoded on receipt; a sample is decoded (from_cdr) only when something needs it.
TEST(CdrOnly, KeepsTheBytesDecodesNothingAndTakesTheKeyFromTheBytes) {
  msg::VelocityCommand_ c;
  c.robot_id("robot_7");
  c.tick(42);
  c.angular(-0.5);
  const std::string bytes = encoded<msg::VelocityCommand_PubSubType>(c);
  CdrOnly<msg::VelocityCommand_PubSubType> dut;
  EXPECT_EQ(std::string(dut.getName()), std::string(type::kVelocityCommand));
  EXPECT_EQ(dut.m_typeSize, msg::VelocityCommand_PubSubType().m_typeSize);
  EXPECT_EQ(dut.m_isGetKeyDefined, msg::VelocityCommand_PubSubType().m_isGetKeyDefined);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  CdrBytes<msg::VelocityCommand_> got;
  ASSERT_TRUE(dut.deserialize(&payload, &got));
  EXPECT_EQ(got.cdr, bytes);
  msg::VelocityCommand_ decoded;
  ASSERT_TRUE(from_cdr<msg::VelocityCommand_PubSubType>(got.cdr, decoded));
  EXPECT_EQ(decoded.robot_id(), "robot_7");
  EXPECT_EQ(decoded.tick(), 42u);
  eprosima::fastrtps::rtps::InstanceHandle_t a, b;
  ASSERT_TRUE(dut.getKey(&got, &a));
  ASSERT_TRUE(msg::VelocityCommand_PubSubType().getKey(&c, &b));
  EXPECT_EQ(a, b);
  EXPECT_FALSE(dut.serialize(&got, &payload)) << "for readers only";
  // Nothing decoded: a payload that is not a sample is kept as it came (and has no key), where the
  // decoding type support refuses it (the control).
  payload.length = 6;
  ASSERT_TRUE(dut.deserialize(&payload, &got));
  EXPECT_EQ(got.cdr, bytes.substr(0, 6));
  EXPECT_FALSE(dut.getKey(&got, &a));
  WithCdr<msg::VelocityCommand_> raw;
  EXPECT_FALSE(RawCdr<msg::VelocityCommand_PubSubType>().deserialize(&payload, &raw));
}

TEST(Endpoints, ABytesOnlyReaderReceivesTheWritersBytes) {
  Participant pub(test_dds(), QosRoles{}, TimeScale{}, "dds_test_bytes_pub");
  Participant sub(test_dds(), QosRoles{}, TimeScale{}, "dds_test_bytes_sub");
  std::mutex m;
  std::vector<std::string> got;
  Reader<CdrOnly<msg::VelocityCommand_PubSubType>>::Options o;
  o.on_sample = [&](const CdrBytes<msg::VelocityCommand_>& c, const auto&) {
    std::lock_guard<std::mutex> l(m);
    got.push_back(c.cdr);
  };
  Reader<CdrOnly<msg::VelocityCommand_PubSubType>> reader(sub, topic::kCmdVel, o);
  Writer<msg::VelocityCommand_PubSubType> writer(pub, topic::kCmdVel);
  ASSERT_TRUE(eventually([&] { return writer.matched() == 1; }));
  std::vector<std::string> sent;
  for (int i = 0; i < 3; ++i) {
    msg::VelocityCommand_ c;
    c.robot_id("robot_" + std::to_string(i));
    c.tick(static_cast<std::uint64_t>(100 + i));
    sent.push_back(encoded<msg::VelocityCommand_PubSubType>(c));
    ASSERT_TRUE(writer.write(c));
  }
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> l(m);
    return got.size() == 3;
  }));
  std::lock_guard<std::mutex> l(m);
  EXPECT_EQ(got, sent);
}

TEST(Participant, RawAndPlainTypeSupportsShareATypeNameOnlyWhereSafe) {
  {
    Participant p(test_dds(), QosRoles{}, TimeScale{}, "dds_test_raw_first");
    p.register_type<RawCdr<msg::RobotStatus_PubSubType>>();
    EXPECT_NO_THROW(Writer<msg::RobotStatus_PubSubType>(p, topic::kStatus));      // serializes plain samples
    EXPECT_NO_THROW(Reader<RawCdr<msg::RobotStatus_PubSubType>>(p, topic::kStatus));
    EXPECT_THROW(Reader<msg::RobotStatus_PubSubType>(p, topic::kStatus), std::runtime_error);  // would overrun
  }
  {
    Participant p(test_dds(), QosRoles{}, TimeScale{}, "dds_test_plain_first");
    Writer<msg::RobotStatus_PubSubType> w(p, topic::kStatus);
    EXPECT_THROW(Reader<RawCdr<msg::RobotStatus_PubSubType>>(p, topic::kStatus), std::runtime_error);
    EXPECT_THROW(p.register_type<RawCdr<msg::RobotStatus_PubSubType>>(), std::runtime_error);
    EXPECT_NO_THROW(Reader<msg::RobotStatus_PubSubType>(p, topic::kStatus));
  }
}

TEST(Endpoints, ARawReaderReceivesTheWritersBytes) {
  Participant pub(test_dds(), QosRoles{}, TimeScale{}, "dds_test_raw_pub");
  Participant sub(test_dds(), QosRoles{}, TimeScale{}, "dds_test_raw_sub");
  std::mutex m;
  std::vector<std::pair<std::string, std::string>> got;  // robot, cdr
  Reader<RawCdr<msg::VelocityCommand_PubSubType>>::Options o;
  o.on_sample = [&](const WithCdr<msg::VelocityCommand_>& c, const auto&) {
    std::lock_guard<std::mutex> l(m);
    got.emplace_back(c.robot_id(), c.cdr);
  };
  Reader<RawCdr<msg::VelocityCommand_PubSubType>> reader(sub, topic::kCmdVel, o);
  Writer<msg::VelocityCommand_PubSubType> writer(pub, topic::kCmdVel);
  ASSERT_TRUE(eventually([&] { return writer.matched() == 1; }));
  std::vector<std::string> sent;
  for (int i = 0; i < 3; ++i) {
    msg::VelocityCommand_ c;
    c.robot_id("robot_" + std::to_string(i));
    c.tick(static_cast<std::uint64_t>(100 + i));
    c.linear(0.1 * i);
    sent.push_back(encoded<msg::VelocityCommand_PubSubType>(c));
    ASSERT_TRUE(writer.write(c));
  }
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> l(m);
    return got.size() == 3;
  }));
  std::lock_guard<std::mutex> l(m);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(got[static_cast<std::size_t>(i)].first, "robot_" + std::to_string(i));
    EXPECT_EQ(got[static_cast<std::size_t>(i)].second, sent[static_cast<std::size_t>(i)]) << i;
  }
}

TEST(Endpoints, KeyedSamplesRoundTripAndTheKeyFilterSelectsRobots) {
  Participant pub(test_dds(), QosRoles{}, TimeScale{}, "dds_test_pub");
  Participant sub(test_dds(), QosRoles{}, TimeScale{}, "dds_test_sub");
  std::mutex m;
  std::multiset<std::string> all, only_two;
  int sentinels = 0;
  Reader<msg::VelocityCommand_PubSubType>::Options all_opts;
  all_opts.on_sample = [&](const msg::VelocityCommand_& c, const auto& info) {
    EXPECT_TRUE(info.valid_data);
    std::lock_guard<std::mutex> l(m);
    if (c.tick() == kSentinelTick)
      ++sentinels;
    else
      all.insert(c.robot_id());
  };
  Reader<msg::VelocityCommand_PubSubType> reader_all(sub, topic::kCmdVel, all_opts);
  Reader<msg::VelocityCommand_PubSubType>::Options filtered;
  filtered.keys = {"robot_2"};
  filtered.on_sample = [&](const msg::VelocityCommand_& c, const auto&) {
    std::lock_guard<std::mutex> l(m);
    if (c.tick() == kSentinelTick)
      ++sentinels;
    else
      only_two.insert(c.robot_id());
  };
  Reader<msg::VelocityCommand_PubSubType> reader_two(sub, topic::kCmdVel, filtered);
  Writer<msg::VelocityCommand_PubSubType> writer(pub, topic::kCmdVel);
  ASSERT_TRUE(eventually([&] { return writer.matched() == 2; })) << "writer matched " << writer.matched();
  for (const char* id : {"robot_1", "robot_2", "robot_3"}) {
    msg::VelocityCommand_ c;
    c.robot_id(id);
    c.linear(0.1);
    ASSERT_TRUE(writer.write(c));
  }
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> l(m);
    return all.size() == 3 && only_two.size() == 1;
  }));
  // Nothing more comes: both readers have the sentinel, written after the three.
  ASSERT_TRUE(writer.write(sentinel("robot_2")));
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> l(m);
    return sentinels == 2;
  }));
  std::lock_guard<std::mutex> l(m);
  EXPECT_EQ(all.size(), 3u);
  EXPECT_EQ(only_two, (std::multiset<std::string>{"robot_2"}));
}

TEST(Endpoints, AKeyFilteredReaderCanBeReKeyed) {
  Participant pub(test_dds(), QosRoles{}, TimeScale{}, "dds_test_rekey_pub");
  Participant sub(test_dds(), QosRoles{}, TimeScale{}, "dds_test_rekey_sub");
  std::mutex m;
  std::vector<std::string> got;
  int sentinels = 0;
  Reader<msg::VelocityCommand_PubSubType>::Options o;
  o.keys = {"robot_1"};
  o.on_sample = [&](const msg::VelocityCommand_& c, const auto&) {
    std::lock_guard<std::mutex> l(m);
    if (c.tick() == kSentinelTick)
      ++sentinels;
    else
      got.push_back(c.robot_id());
  };
  Reader<msg::VelocityCommand_PubSubType> reader(sub, topic::kCmdVel, o);
  Writer<msg::VelocityCommand_PubSubType> writer(pub, topic::kCmdVel);
  ASSERT_TRUE(eventually([&] { return writer.matched() == 1; }));
  auto write_both = [&] {
    for (const char* id : {"robot_1", "robot_2"}) {
      msg::VelocityCommand_ c;
      c.robot_id(id);
      ASSERT_TRUE(writer.write(c));
    }
  };
  write_both();
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> l(m);
    return !got.empty();
  }));
  EXPECT_FALSE(reader.set_keys({"robot_1", "robot_2"}));  // the expression has one parameter
  // Everything written so far has come (the sentinel was written after it), before the keys change.
  ASSERT_TRUE(writer.write(sentinel("robot_1")));
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> l(m);
    return sentinels == 1;
  }));
  ASSERT_TRUE(reader.set_keys({"robot_2"}));
  // Until the writer has the new filter the reader's own filter applies: never robot_1 again.
  {
    std::lock_guard<std::mutex> l(m);
    got.clear();
  }
  ASSERT_TRUE(eventually([&] {
    write_both();
    std::lock_guard<std::mutex> l(m);
    return !got.empty();
  }));
  // Nothing more comes: the reader has the sentinel, written after every robot_1 sample.
  ASSERT_TRUE(writer.write(sentinel("robot_2")));
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> l(m);
    return sentinels == 2;
  }));
  std::lock_guard<std::mutex> l(m);
  for (const auto& id : got) EXPECT_EQ(id, "robot_2");
}

TEST(Endpoints, KeyedTopicsHoldMoreThanTenInstancesForLateJoinersAndForgetUnregisteredOnes) {
  // Fast DDS's default resource limits cap a reader and a writer at 10
  // instances; the QoS mapping lifts that (robots, alerts, victims are many).
  QosRoles roles;
  roles.alert.history_depth = 1;
  Participant pub(test_dds(), roles, TimeScale{}, "dds_test_instances_pub");
  Writer<msg::VelocityCommand_PubSubType>::Options wo;
  wo.role = roles.alert;  // reliable, transient local, keep last 1 per instance
  Writer<msg::VelocityCommand_PubSubType> writer(pub, topic::kCmdVel, wo);
  constexpr int kInstances = 40;
  for (int i = 0; i < kInstances; ++i) {
    msg::VelocityCommand_ c;
    c.robot_id("robot_" + std::to_string(i));
    ASSERT_TRUE(writer.write(c)) << "instance " << i;
  }
  msg::VelocityCommand_ gone;
  gone.robot_id("robot_0");
  ASSERT_TRUE(writer.unregister(gone));
  Participant sub(test_dds(), roles, TimeScale{}, "dds_test_instances_sub");
  std::mutex m;
  std::set<std::string> seen;
  int sentinels = 0;
  Reader<msg::VelocityCommand_PubSubType>::Options ro;
  ro.role = roles.alert;
  ro.on_sample = [&](const msg::VelocityCommand_& c, const auto&) {
    std::lock_guard<std::mutex> l(m);
    if (c.tick() == kSentinelTick)
      ++sentinels;
    else
      seen.insert(c.robot_id());
  };
  Reader<msg::VelocityCommand_PubSubType> late(sub, topic::kCmdVel, ro);
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> l(m);
    return seen.size() == kInstances - 1;
  })) << "late joiner received " << seen.size() << " of " << kInstances - 1 << " instances";
  // The whole history has come: a sample written after the late joiner matched (in order after
  // every one the writer holds for it) has come too.
  ASSERT_TRUE(eventually([&] { return writer.matched() == 1; }));
  ASSERT_TRUE(writer.write(sentinel("robot_sentinel")));
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> l(m);
    return sentinels == 1;
  }));
  std::lock_guard<std::mutex> l(m);
  EXPECT_EQ(seen.count("robot_0"), 0u) << "an unregistered instance is not replayed to late joiners";
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(kInstances - 1));
}

TEST(Endpoints, PollingReaderTakesWhatWasWritten) {
  Participant p(test_dds(), QosRoles{}, TimeScale{}, "dds_test_poll");
  std::atomic<int> wakeups{0};
  Reader<msg::RobotStatus_PubSubType>::Options o;
  o.on_data_ready = [&] { ++wakeups; };
  Reader<msg::RobotStatus_PubSubType> reader(p, topic::kStatus, o);
  Writer<msg::RobotStatus_PubSubType> writer(p, topic::kStatus);
  ASSERT_TRUE(eventually([&] { return writer.matched() == 1; }));
  msg::RobotStatus_ s;
  s.robot_id("robot_9");
  s.tick(42);
  ASSERT_TRUE(writer.write(s));
  ASSERT_TRUE(eventually([&] { return wakeups.load() > 0; }));
  msg::RobotStatus_ got;
  Reader<msg::RobotStatus_PubSubType>::Info info;
  ASSERT_TRUE(reader.take_next(got, info));
  EXPECT_EQ(got.robot_id(), "robot_9");
  EXPECT_EQ(got.tick(), 42u);
  EXPECT_FALSE(reader.take_next(got, info));
}

// A lockstep stream's QoS comes from the topic table at both ends: a writer and a reader created
// through it match, and a reader that joins after samples went out still gets them (durable in
// lockstep); in real time the same stream keeps its role.
TEST(LockstepStreams, WriterAndReaderFromTheTableMatchAndALateReaderGetsWhatWentOutBeforeIt) {
  const TimeScale lockstep{true, 1.0};
  Participant pub(test_dds(), QosRoles{}, lockstep, "dds_test_lockstep_pub");
  Participant sub(test_dds(), QosRoles{}, lockstep, "dds_test_lockstep_sub");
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
  ASSERT_TRUE(eventually([&] { return w.matched() == 1 && r.matched() == 1; }, 10000))
      << "the writer and the reader of a lockstep stream did not match";
  ASSERT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> l(m);
    return ticks.size() == 10;
  }, 10000)) << "a late reader did not get the writer's history";
  {
    std::lock_guard<std::mutex> l(m);
    EXPECT_EQ(ticks, (std::vector<std::uint64_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
  }
  // Both ends as created: durable, with the table's history, and compatible.
  const eprosima::fastdds::dds::DataWriterQos& wq = w.native()->get_qos();
  const eprosima::fastdds::dds::DataReaderQos& rq = r.native()->get_qos();
  EXPECT_EQ(wq.durability().kind, eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(rq.durability().kind, eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_GE(wq.history().depth, lockstep_qos::kCandidates.history);
  EXPECT_GE(rq.history().depth, lockstep_qos::kCandidates.history);
  EXPECT_EQ(incompatibility(wq, rq), "");
}

// The operator's interaction counts of tick 0 go out while a trial still waits at tick 0, maybe
// before the trials runner's reader matched the bridge's writer (under DDS Security its handshake
// can end later): in lockstep that reader still gets every version counted before it, or the first
// row of a trial counts 0 interactions instead of 1 (security_trials_test). The control: in real
// time the same late reader gets only what is written after it matched.
std::vector<std::uint64_t> interaction_totals_seen_by_a_late_reader(bool lockstep, const std::string& name) {
  const TimeScale clock{lockstep, 1.0};
  Participant pub(test_dds(), QosRoles{}, clock, name + "_pub");
  Participant sub(test_dds(), QosRoles{}, clock, name + "_sub");
  Writer<msg::InteractionCounts_PubSubType> w(pub, topic::kInteractions);
  msg::InteractionCounts_ c;
  c.operator_id("trials_operator");
  for (std::uint64_t total = 1; total <= 3; ++total) {  // before any reader exists
    c.total(total);
    EXPECT_TRUE(w.write(c));
  }
  std::mutex m;
  std::vector<std::uint64_t> totals;
  Reader<msg::InteractionCounts_PubSubType>::Options o;
  o.on_sample = [&](const msg::InteractionCounts_& s, const auto&) {
    std::lock_guard<std::mutex> l(m);
    totals.push_back(s.total());
  };
  Reader<msg::InteractionCounts_PubSubType> r(sub, topic::kInteractions, o);
  EXPECT_TRUE(eventually([&] { return w.matched() == 1 && r.matched() == 1; }, 10000)) << name << ": not matched";
  c.total(4);  // after the match: once it is here, everything the writer would give the reader has come
  EXPECT_TRUE(w.write(c));
  EXPECT_TRUE(eventually([&] {
    std::lock_guard<std::mutex> l(m);
    return !totals.empty() && totals.back() == 4;
  }, 10000)) << name << ": the sample written after the match did not arrive";
  std::lock_guard<std::mutex> l(m);
  return totals;
}

TEST(LockstepStreams, ALateReaderOfTheInteractionCountsGetsEveryVersionCountedBeforeIt) {
  EXPECT_EQ(interaction_totals_seen_by_a_late_reader(true, "dds_test_counts_lockstep"),
            (std::vector<std::uint64_t>{1, 2, 3, 4}));
  // Control: volatile in real time, so the check above can fail.
  EXPECT_EQ(interaction_totals_seen_by_a_late_reader(false, "dds_test_counts_rt"), (std::vector<std::uint64_t>{4}));
}

TEST(LockstepStreams, InRealTimeTheSameStreamKeepsItsRole) {
  Participant p(test_dds(), QosRoles{}, TimeScale{false, 1.0}, "dds_test_lockstep_rt");
  Writer<msg::VictimCandidates_PubSubType> w(p, topic::kVictimCandidates);
  Reader<msg::VictimCandidates_PubSubType> r(p, topic::kVictimCandidates);
  EXPECT_EQ(w.native()->get_qos().durability().kind, eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(r.native()->get_qos().durability().kind, eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(r.native()->get_qos().history().depth, QosRoles{}.state.history_depth);
  EXPECT_TRUE(eventually([&] { return w.matched() == 1 && r.matched() == 1; }, 10000));
}

}  // namespace
}  // namespace usar::dds
