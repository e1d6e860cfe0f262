// CdrPassthrough (common/dds/raw_cdr.h), the replay's type support: it puts recorded bytes on
// the wire unchanged and keys the sample as the generated type does; bytes that are not the type
// are refused. No DDS participant is needed.
#include <gtest/gtest.h>
#include <usar_idl/sensorsPubSubTypes.h>

#include "common/dds/raw_cdr.h"

namespace usar::dds {
namespace {

namespace msg = usar_msgs::msg::dds_;

/// The bytes the generated type support puts on the wire for `f`.
std::string wire(msg::SensorFrame_ f) {
  msg::SensorFrame_PubSubType t;
  eprosima::fastrtps::rtps::SerializedPayload_t p(t.getSerializedSizeProvider(&f)());
  return t.serialize(&f, &p) ? std::string(reinterpret_cast<const char*>(p.data), p.length) : std::string();
}

msg::SensorFrame_ frame() {
  msg::SensorFrame_ f;
  f.robot_id("robot_2");
  f.tick(42);
  return f;
}

TEST(CdrPassthrough, SerializesTheRecordedBytesUnchanged) {
  std::string cdr = wire(frame());
  ASSERT_GT(cdr.size(), 4u);
  ASSERT_EQ(cdr[3], 0) << "the generated code writes no encapsulation options";
  cdr[3] = 1;  // another writer's options: re-encoding would drop them, passing through keeps them
  CdrPassthrough<msg::SensorFrame_PubSubType> dut;
  CdrPassthrough<msg::SensorFrame_PubSubType>::type sample;
  ASSERT_TRUE(dut.decode(cdr, sample));
  EXPECT_EQ(sample.robot_id(), "robot_2");
  EXPECT_EQ(sample.tick(), 42u);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(dut.getSerializedSizeProvider(&sample)());
  ASSERT_TRUE(dut.serialize(&sample, &payload));
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(payload.data), payload.length), cdr);
  EXPECT_EQ(payload.encapsulation, CDR_LE);
}

TEST(CdrPassthrough, KeysTheSampleAsTheGeneratedTypeDoes) {
  msg::SensorFrame_ f = frame();
  msg::SensorFrame_PubSubType generated;
  eprosima::fastrtps::rtps::InstanceHandle_t expected, got;
  ASSERT_TRUE(generated.getKey(&f, &expected));
  CdrPassthrough<msg::SensorFrame_PubSubType> dut;
  CdrPassthrough<msg::SensorFrame_PubSubType>::type sample;
  ASSERT_TRUE(dut.decode(wire(f), sample));
  ASSERT_TRUE(dut.getKey(&sample, &got));
  EXPECT_EQ(got, expected);
  EXPECT_EQ(std::string(dut.getName()), "usar_msgs::msg::dds_::SensorFrame_");
}

TEST(CdrPassthrough, RefusesBytesThatAreNotTheType) {
  CdrPassthrough<msg::SensorFrame_PubSubType> dut;
  CdrPassthrough<msg::SensorFrame_PubSubType>::type sample;
  const std::string cdr = wire(frame());
  EXPECT_FALSE(dut.decode(cdr.substr(0, 9), sample)) << "a truncated sample was accepted";
  EXPECT_TRUE(dut.decode(cdr, sample)) << "control: the whole sample decodes";
  sample.cdr = "ab";  // shorter than an encapsulation header
  eprosima::fastrtps::rtps::SerializedPayload_t payload(64);
  EXPECT_FALSE(dut.serialize(&sample, &payload));
}

}  // namespace
}  // namespace usar::dds
