// The recorder pipe's frames: every kind survives encode/decode, fed whole or byte by byte;
// malformed input is refused with a reason.
#include <gtest/gtest.h>

#include "recorder/core/frames.h"

namespace usar::recorder {
namespace {

std::vector<Frame> decode_all(const std::string& bytes, std::size_t piece) {
  FrameDecoder d;
  std::vector<Frame> out;
  for (std::size_t i = 0; i < bytes.size(); i += piece) {
    d.feed(std::string_view(bytes).substr(i, piece));
    while (auto f = d.next()) out.push_back(*f);
  }
  EXPECT_EQ(d.pending(), 0u);
  return out;
}

TEST(Frames, EveryKindRoundTripsWholeAndByteByByte) {
  Sample s;
  s.channel = 7;
  s.sequence = 0x1122334455667788ull;
  s.log_ns = 12'300'000'000ull;
  s.publish_ns = 12'300'000'001ull;
  s.cdr = std::string("\x00\x01\x00\x00\xff\x00 payload", 14);
  const std::string bytes = encode(Hello{"{\"idl\":\"x\"}"}) + encode(ChannelDef{7, "rt/usar/clock", "T_", "g|1"}) +
                            encode(s) + encode(InstanceChange{7, 9}) + encode(Go{});
  for (std::size_t piece : {bytes.size(), std::size_t{1}, std::size_t{5}}) {
    const auto f = decode_all(bytes, piece);
    ASSERT_EQ(f.size(), 5u);
    EXPECT_EQ(std::get<Hello>(f[0]).json, "{\"idl\":\"x\"}");
    const auto& c = std::get<ChannelDef>(f[1]);
    EXPECT_EQ(c.id, 7u);
    EXPECT_EQ(c.topic, "rt/usar/clock");
    EXPECT_EQ(c.type, "T_");
    EXPECT_EQ(c.writer, "g|1");
    const auto& m = std::get<Sample>(f[2]);
    EXPECT_EQ(m.channel, 7u);
    EXPECT_EQ(m.sequence, s.sequence);
    EXPECT_EQ(m.log_ns, s.log_ns);
    EXPECT_EQ(m.publish_ns, s.publish_ns);
    EXPECT_EQ(m.cdr, s.cdr);
    EXPECT_EQ(std::get<InstanceChange>(f[3]).sequence, 9u);
    EXPECT_TRUE(std::holds_alternative<Go>(f[4]));
  }
}

TEST(Frames, AnIncompleteFrameWaitsForTheRest) {
  const std::string bytes = encode(InstanceChange{1, 2});
  FrameDecoder d;
  d.feed(std::string_view(bytes).substr(0, bytes.size() - 1));
  EXPECT_FALSE(d.next());
  d.feed(std::string_view(bytes).substr(bytes.size() - 1));
  EXPECT_TRUE(d.next());
}

TEST(Frames, MalformedFramesAreRefusedWithAReason) {
  FrameDecoder unknown;
  unknown.feed(std::string("\x01\x00\x00\x00Z", 5));
  try {
    unknown.next();
    FAIL() << "an unknown kind was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown frame kind 'Z'"), std::string::npos) << e.what();
  }
  FrameDecoder short_body;
  short_body.feed(std::string("\x03\x00\x00\x00M\x01\x02", 7));  // a sample needs 28 bytes of fields
  EXPECT_THROW(short_body.next(), std::runtime_error);
  FrameDecoder empty;
  empty.feed(std::string("\x00\x00\x00\x00", 4));
  EXPECT_THROW(empty.next(), std::runtime_error);
  // Control: a well-formed frame of the same kind decodes.
  FrameDecoder good;
  good.feed(encode(Go{}));
  EXPECT_TRUE(good.next());
}

}  // namespace
}  // namespace usar::recorder
