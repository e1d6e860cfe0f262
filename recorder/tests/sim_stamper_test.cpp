// Sim-time stamps: the newest clock, never decreasing; samples before the first clock are held
// and get its time; with no clock at all they get 0.
#include <gtest/gtest.h>

#include "recorder/core/sim_stamper.h"

namespace usar::recorder {
namespace {

Sample sample(std::uint64_t seq) {
  Sample s;
  s.sequence = seq;
  return s;
}

TEST(SimStamper, SamplesBeforeTheFirstClockAreHeldAndGetItsTime) {
  SimStamper dut;
  EXPECT_TRUE(dut.on_sample(sample(1)).empty());
  EXPECT_TRUE(dut.on_sample(sample(2)).empty());
  const auto released = dut.on_clock(5'000'000'000ull);
  ASSERT_EQ(released.size(), 2u);
  EXPECT_EQ(released[0].sequence, 1u);
  EXPECT_EQ(released[1].sequence, 2u);
  for (const auto& s : released) {
    EXPECT_EQ(s.log_ns, 5'000'000'000ull);
    EXPECT_EQ(s.publish_ns, 5'000'000'000ull);
  }
}

TEST(SimStamper, SamplesGetTheNewestClockAndTimeNeverGoesBack) {
  SimStamper dut;
  dut.on_clock(1'000);
  EXPECT_EQ(dut.on_sample(sample(1)).at(0).log_ns, 1'000u);
  EXPECT_TRUE(dut.on_clock(2'000).empty());
  EXPECT_EQ(dut.on_sample(sample(2)).at(0).log_ns, 2'000u);
  dut.on_clock(1'500);  // a late (best-effort, reordered) clock sample
  EXPECT_EQ(dut.on_sample(sample(3)).at(0).log_ns, 2'000u);
}

TEST(SimStamper, WithoutAClockHeldSamplesGetZeroAtTheLimitOrAtTheEnd) {
  SimStamper bounded(3);
  EXPECT_TRUE(bounded.on_sample(sample(1)).empty());
  EXPECT_TRUE(bounded.on_sample(sample(2)).empty());
  const auto released = bounded.on_sample(sample(3));
  ASSERT_EQ(released.size(), 3u);
  EXPECT_EQ(released[2].log_ns, 0u);
  EXPECT_EQ(bounded.on_sample(sample(4)).size(), 1u) << "after the limit, samples pass at once";

  SimStamper ended;
  ended.on_sample(sample(1));
  const auto at_end = ended.finish();
  ASSERT_EQ(at_end.size(), 1u);
  EXPECT_EQ(at_end[0].log_ns, 0u);
  EXPECT_TRUE(ended.finish().empty());
}

}  // namespace
}  // namespace usar::recorder
