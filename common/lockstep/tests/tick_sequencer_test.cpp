// The generic tick sequencer: a consumer gets its inputs tick by tick in one order, whatever order
// they were delivered in (intervention/tests/tick_sequencer_test.cpp tests the service's use).
#include "common/lockstep/tick_sequencer.h"

#include <gtest/gtest.h>

namespace usar::lockstep {
namespace {

// Streams as missing() checks them: "a" every tick, "b" every 2nd; released b before a.
constexpr std::size_t kA = 0, kB = 1;

class TickSequencerTest : public ::testing::Test {
 protected:
  TickSequencer<std::string> dut_{{{"a", 1}, {"b", 2}}, {kB, kA}, "records", 3};
  std::vector<std::string> out_;
};

TEST_F(TickSequencerTest, ReleasesACompleteTickInOneOrderWhateverOrderItCameIn) {
  EXPECT_TRUE(dut_.hold(kA, "m2", 0, "a:m2:0"));
  EXPECT_FALSE(dut_.release(out_)) << "no team yet";
  EXPECT_EQ(dut_.missing(), "the team (world info)");
  dut_.set_team({"m2", "m1"});
  EXPECT_TRUE(dut_.hold(kA, "m1", 1, "a:m1:1"));  // a later tick's first
  EXPECT_TRUE(dut_.hold_shared(0, "shared:0"));
  EXPECT_TRUE(dut_.hold(kB, "m2", 0, "b:m2:0"));
  EXPECT_TRUE(dut_.hold(kA, "m1", 0, "a:m1:0"));
  EXPECT_FALSE(dut_.release(out_));
  EXPECT_EQ(dut_.missing(), "tick 0: m1 b");
  EXPECT_TRUE(dut_.hold(kB, "m1", 0, "b:m1:0"));
  ASSERT_TRUE(dut_.release(out_));
  EXPECT_EQ(out_, (std::vector<std::string>{"shared:0", "b:m1:0", "a:m1:0", "b:m2:0", "a:m2:0"}));
  out_.clear();
  EXPECT_EQ(dut_.next_tick(), 1u);
  EXPECT_TRUE(dut_.hold(kA, "m2", 0, "a:m2:0")) << "a repeat of a released tick is dropped";
  EXPECT_FALSE(dut_.hold_shared(0, "shared:0")) << "a shared input of a released tick is handed over";
  EXPECT_EQ(dut_.late(), 0u);
  // Tick 1 needs only stream a (b is every 2nd tick).
  EXPECT_TRUE(dut_.hold(kA, "m2", 1, "a:m2:1"));
  ASSERT_TRUE(dut_.release(out_));
  EXPECT_EQ(out_, (std::vector<std::string>{"a:m1:1", "a:m2:1"}));
  EXPECT_FALSE(dut_.holding());
}

TEST_F(TickSequencerTest, ARepeatBeforeItsTickIsReleasedReplacesWhatCame) {
  dut_.set_team({"m1"});
  dut_.hold(kA, "m1", 0, "first");
  dut_.hold(kA, "m1", 0, "second");
  dut_.hold(kB, "m1", 0, "b");
  ASSERT_TRUE(dut_.release(out_));
  EXPECT_EQ(out_, (std::vector<std::string>{"b", "second"}));
}

TEST_F(TickSequencerTest, DelayedRecordsGoFirstAtTheirDueTickOnceTheProducerCoversIt) {
  dut_.set_team({"m1"});
  auto tick = [&](Tick t) {
    dut_.hold(kA, "m1", t, "a" + std::to_string(t));
    if (t % 2 == 0) dut_.hold(kB, "m1", t, "b" + std::to_string(t));
  };
  EXPECT_TRUE(dut_.hold_delayed(1, 9, "r9@1"));
  EXPECT_TRUE(dut_.hold_delayed(1, 4, "r4@1"));
  EXPECT_TRUE(dut_.holding());
  for (Tick t = 0; t <= 3; ++t) tick(t);
  for (Tick t = 0; t <= 2; ++t) ASSERT_TRUE(dut_.release(out_)) << "no progress yet: nothing to wait for";
  dut_.delayed_progress().on_progress(0, 2);  // decided through 0, its last record numbered 2
  EXPECT_FALSE(dut_.release(out_)) << dut_.missing();
  EXPECT_EQ(dut_.missing(), "tick 3: records through tick 0");
  dut_.delayed_progress().on_record(2);
  out_.clear();
  ASSERT_TRUE(dut_.release(out_));
  EXPECT_EQ(out_, std::vector<std::string>{"a3"});
  tick(4);
  dut_.delayed_progress().on_progress(1, 2);
  ASSERT_TRUE(dut_.release(out_));
  EXPECT_EQ(out_, (std::vector<std::string>{"a3", "r4@1", "r9@1", "b4", "a4"})) << "due at 4, by key";
  EXPECT_FALSE(dut_.hold_delayed(1, 5, "r5@1")) << "due at 4, which went: late, handed over";
  EXPECT_EQ(dut_.late(), 1u);
}

TEST_F(TickSequencerTest, AForcedTickGoesAsItIsAndWhatComesForItLaterIsLate) {
  dut_.set_team({"m1", "m2"});
  dut_.hold(kA, "m1", 0, "a:m1:0");
  dut_.hold(kB, "m1", 0, "b:m1:0");
  EXPECT_FALSE(dut_.release(out_));
  EXPECT_EQ(dut_.missing(), "tick 0: m2 a, m2 b");
  ASSERT_TRUE(dut_.release(out_, true));
  EXPECT_EQ(dut_.forced(), 1u);
  EXPECT_EQ(out_, (std::vector<std::string>{"b:m1:0", "a:m1:0"}));
  EXPECT_FALSE(dut_.hold(kA, "m2", 0, "a:m2:0")) << "late: the caller hands it over";
  EXPECT_FALSE(dut_.hold(kA, "m1", 0, "a:m1:0")) << "whatever comes for a forced tick is late";
  EXPECT_EQ(dut_.late(), 2u);
}

TEST_F(TickSequencerTest, WithoutATeamNothingIsReleasedEvenWhenForced) {
  dut_.hold(kA, "m1", 0, "a");
  EXPECT_FALSE(dut_.release(out_, true));
  EXPECT_EQ(dut_.forced(), 0u);
  EXPECT_TRUE(dut_.holding());
}

}  // namespace
}  // namespace usar::lockstep
