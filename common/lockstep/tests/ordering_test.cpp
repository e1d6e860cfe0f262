// Tick ordering of per-robot batches and whole-tick assembly: the outcome does not depend on the
// order DDS delivered the samples in.
#include <gtest/gtest.h>

#include "common/lockstep/tick_order.h"
#include "common/lockstep/whole_ticks.h"

namespace usar::lockstep {
namespace {

TEST(TickOrdered, ReleasesInTickThenRobotOrderOnceEveryRobotHasReported) {
  TickOrdered<int> o({"robot_1", "robot_2"}, 5);
  o.add("robot_2", 1, 21);
  EXPECT_TRUE(o.release().empty());  // robot_1 has not reported yet
  o.add("robot_1", 1, 11);
  o.add("robot_1", 2, 12);
  auto r = o.release();  // tick 1 from both; tick 2 waits for robot_2
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].robot, "robot_1");
  EXPECT_EQ(r[1].robot, "robot_2");
  EXPECT_EQ(o.pending(), 1u);
  // A silent robot holds nothing back for more than max_lag ticks.
  for (Tick t = 3; t <= 8; ++t) o.add("robot_1", t, static_cast<int>(t));
  r = o.release();
  ASSERT_EQ(r.size(), 2u);  // ticks 2 and 3 (8 - 5)
  EXPECT_EQ(r[0].tick, 2u);
  EXPECT_EQ(r[1].tick, 3u);
  EXPECT_EQ(o.released_through(), 3u);
  EXPECT_EQ(o.stale_releases(), 1u) << "released because they were old, not because robot_2 reported";
}

// Tick 0 is a tick like any other: nothing of it goes before every robot reported (the control:
// once they have, it goes, in robot order), and nothing counts as released before.
TEST(TickOrdered, TickZeroWaitsForEveryRobotToo) {
  TickOrdered<int> o({"robot_1", "robot_2"}, 5);
  o.add("robot_2", 0, 20);
  EXPECT_TRUE(o.release().empty()) << "robot_1 may still send tick 0";
  EXPECT_FALSE(o.released_any());
  o.add("robot_1", 0, 10);
  const auto r = o.release();
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].robot, "robot_1");
  EXPECT_EQ(r[1].robot, "robot_2");
  EXPECT_TRUE(o.released_any());
  EXPECT_EQ(o.released_through(), 0u);
  EXPECT_EQ(o.stale_releases(), 0u);
}

TEST(TickOrdered, ReportsHowFarEverythingHasBeenReleased) {
  TickOrdered<int> o({"robot_1", "robot_2"});
  o.add("robot_1", 2, 0);
  o.release();
  EXPECT_EQ(o.released_through(), 0u) << "robot_2 has not reported";
  o.add("robot_2", 2, 0);
  o.release();
  EXPECT_EQ(o.released_through(), 2u);
  o.add("robot_1", 4, 0);
  o.release();
  EXPECT_EQ(o.released_through(), 2u) << "robot_2 may still send tick 3 or 4";
  o.add("robot_2", 6, 0);
  EXPECT_EQ(o.release().size(), 1u);  // robot_1's tick 4; robot_2's 6 waits for robot_1
  EXPECT_EQ(o.released_through(), 4u);
  EXPECT_EQ(o.stale_releases(), 0u);
}

// Whatever order the batches come in, the same sequence goes out.
TEST(TickOrdered, TheReleasedSequenceDoesNotDependOnTheDeliveryOrder) {
  const std::vector<std::pair<std::string, Tick>> sent = {{"a", 1}, {"b", 1}, {"c", 1}, {"a", 2}, {"b", 2}, {"c", 2},
                                                         {"a", 3}, {"b", 3}, {"c", 3}};
  auto run = [&](std::vector<std::size_t> order) {
    TickOrdered<std::string> o({"a", "b", "c"});
    std::vector<std::string> out;
    for (std::size_t i : order) {
      o.add(sent[i].first, sent[i].second, sent[i].first + std::to_string(sent[i].second));
      for (auto& b : o.release()) out.push_back(b.data);
    }
    return out;
  };
  const auto in_order = run({0, 1, 2, 3, 4, 5, 6, 7, 8});
  // Each robot's own batches come in order (one writer), the robots interleave differently.
  EXPECT_EQ(run({2, 5, 8, 0, 3, 6, 1, 4, 7}), in_order);
  EXPECT_EQ(run({1, 4, 0, 2, 5, 3, 7, 8, 6}), in_order);
  EXPECT_EQ(in_order, (std::vector<std::string>{"a1", "b1", "c1", "a2", "b2", "c2", "a3", "b3", "c3"}));
}

struct Sample {
  std::string robot;
  Tick tick = 0;
};

// A late-matched reader gets the writer's durable history robot by robot; the ticks must not care.
TEST(WholeTicks, ComeOutWholeAndInTickOrderWhateverTheDeliveryOrder) {
  auto ticks_of = [](const WholeTicks<Sample>::Ready& r) {
    std::vector<Tick> t;
    for (const auto& [k, obs] : r) t.push_back(k);
    return t;
  };
  WholeTicks<Sample> tt(3, 1);
  WholeTicks<Sample>::Ready got;
  auto add = [&](Tick k, const char* robot) {
    for (auto& r : tt.add(k, robot, {robot, k})) got.push_back(std::move(r));
  };
  for (Tick k = 1; k <= 3; ++k) add(k, "robot_3");  // as Fast DDS delivered a durable history
  EXPECT_TRUE(got.empty()) << "a tick went out before every robot's sample was here";
  for (Tick k = 1; k <= 3; ++k) add(k, "robot_2");
  EXPECT_TRUE(got.empty());
  add(1, "robot_1");
  ASSERT_EQ(ticks_of(got), std::vector<Tick>({1}));
  ASSERT_EQ(got[0].second.size(), 3u);
  EXPECT_EQ(got[0].second[0].robot, "robot_1");  // sorted, whatever came first
  EXPECT_EQ(got[0].second[2].robot, "robot_3");
  add(2, "robot_1");
  add(3, "robot_1");
  EXPECT_EQ(ticks_of(got), std::vector<Tick>({1, 2, 3}));
  add(2, "robot_1");  // a sample for a tick already out: dropped
  EXPECT_EQ(tt.late(), 1u);
  EXPECT_EQ(tt.incomplete(), 0u);
  // A robot that stays silent holds its tick back only until samples 50 ticks newer are here.
  got.clear();
  for (Tick k = 4; k <= 54; ++k) {
    add(k, "robot_1");
    add(k, "robot_2");
  }
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got.front().first, 4u);
  EXPECT_EQ(got.front().second.size(), 2u);
  EXPECT_EQ(tt.incomplete(), 1u) << "only tick 4 was overdue";
  EXPECT_EQ(ticks_of(got).back(), 4u);
}

TEST(WholeTicks, ARepeatedSampleReplacesTheEarlierOne) {
  WholeTicks<Sample> tt(2, 0);
  EXPECT_TRUE(tt.add(0, "a", {"a", 0}).empty());
  EXPECT_TRUE(tt.add(0, "a", {"a-again", 0}).empty()) << "still one robot of two";
  const auto r = tt.add(0, "b", {"b", 0});
  ASSERT_EQ(r.size(), 1u);
  ASSERT_EQ(r[0].second.size(), 2u);
  EXPECT_EQ(r[0].second[0].robot, "a-again");
}

}  // namespace
}  // namespace usar::lockstep
