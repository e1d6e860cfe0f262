// PublishSchedule: which of a robot's outputs a tick publishes (map snapshots and increments,
// status, candidates), without DDS.
#include <gtest/gtest.h>

#include "robot_controller/core/publish_schedule.h"

namespace usar::controller {
namespace {

SimTime at(double s) { return SimTime::from_seconds(s); }

GridGeometry geometry(int cells) {
  GridGeometry g;
  g.resolution = 0.1;
  g.width = cells;
  g.height = cells;
  return g;
}

class PublishScheduleTest : public ::testing::Test {
 protected:
  PublishScheduleTest() {
    config_.map.publish_every_ticks = 5;
    config_.map.snapshot_period_s = 10.0;
  }
  ControllerConfig config_;
  OccupancyGrid grid_{geometry(10), OccupancyRule{}};
};

TEST_F(PublishScheduleTest, TheFirstMapIsASnapshotThenIncrementsEveryPeriodWithChanges) {
  PublishSchedule dut_(config_, 0, 1);
  EXPECT_EQ(dut_.map(at(0.0), 0, grid_), MapPublish::kSnapshot);
  // No changes: nothing, even at a period tick.
  EXPECT_EQ(dut_.map(at(0.5), 5, grid_), MapPublish::kNone);
  grid_.begin_cycle(6);
  ASSERT_TRUE(grid_.hit({0.55, 0.55}));
  for (std::uint64_t t = 6; t < 10; ++t) EXPECT_EQ(dut_.map(at(0.1 * t), t, grid_), MapPublish::kNone) << t;
  EXPECT_EQ(dut_.map(at(1.0), 10, grid_), MapPublish::kIncrement);
}

TEST_F(PublishScheduleTest, ASnapshotEverySnapshotPeriodOfSimTime) {
  PublishSchedule dut_(config_, 0, 1);
  EXPECT_EQ(dut_.map(at(0.0), 0, grid_), MapPublish::kSnapshot);
  EXPECT_EQ(dut_.map(at(9.9), 99, grid_), MapPublish::kNone);
  EXPECT_EQ(dut_.map(at(10.0), 100, grid_), MapPublish::kSnapshot);
  EXPECT_EQ(dut_.map(at(10.1), 101, grid_), MapPublish::kNone);
  EXPECT_EQ(dut_.map(at(20.0), 200, grid_), MapPublish::kSnapshot);
}

TEST_F(PublishScheduleTest, RobotsStaggerTheirSnapshotsAndIncrements) {
  // Robot 1 of 2: its first snapshot is half a period in, its increments one tick later.
  PublishSchedule dut_(config_, 1, 2);
  EXPECT_EQ(dut_.map(at(0.0), 0, grid_), MapPublish::kSnapshot);  // a new grid starts with one
  grid_.begin_cycle(1);
  ASSERT_TRUE(grid_.hit({0.55, 0.55}));
  EXPECT_EQ(dut_.map(at(0.0), 0, grid_), MapPublish::kNone);
  EXPECT_EQ(dut_.map(at(0.4), 4, grid_), MapPublish::kIncrement);  // (4 + 1) % 5 == 0
  EXPECT_EQ(dut_.map(at(4.8), 48, grid_), MapPublish::kNone);
  EXPECT_EQ(dut_.map(at(5.0), 50, grid_), MapPublish::kSnapshot);
}

TEST_F(PublishScheduleTest, ANewGridOrAnOverflowOrANewRunIsASnapshot) {
  PublishSchedule dut_(config_, 0, 1);
  EXPECT_EQ(dut_.map(at(0.0), 0, grid_), MapPublish::kSnapshot);
  OccupancyGrid bigger(geometry(20), OccupancyRule{});
  EXPECT_EQ(dut_.map(at(0.1), 1, bigger), MapPublish::kSnapshot);
  EXPECT_EQ(dut_.map(at(0.2), 2, bigger), MapPublish::kNone);

  OccupancyGrid small(geometry(20), OccupancyRule{}, 1);
  small.begin_cycle(3);
  small.hit({0.55, 0.55});
  small.hit({1.55, 1.55});
  ASSERT_TRUE(small.changes_overflowed());
  EXPECT_EQ(dut_.map(at(0.3), 3, small), MapPublish::kSnapshot);

  dut_.force_snapshot();
  EXPECT_EQ(dut_.map(at(0.4), 4, bigger), MapPublish::kSnapshot);
  EXPECT_EQ(dut_.map(at(0.5), 5, bigger), MapPublish::kNone);
}

TEST_F(PublishScheduleTest, StatusEveryPeriodOfTheSimsTicksAndOnStops) {
  config_.publish.status_every_ticks = 3;
  config_.publish.status_on_stop = true;
  PublishSchedule dut_(config_, 1, 2);
  for (Tick t = 0; t < 12; ++t) {
    EXPECT_EQ(dut_.status_due(t, false), t % 3 == 0) << t;
    EXPECT_TRUE(dut_.status_due(t, true)) << t;
  }
  config_.publish.status_on_stop = false;
  for (Tick t = 0; t < 12; ++t) EXPECT_EQ(dut_.status_due(t, true), t % 3 == 0) << t;
}

TEST_F(PublishScheduleTest, CandidatesEveryPeriodOfTheSimsTicks) {
  config_.publish.candidates_every_ticks = 4;
  PublishSchedule dut_(config_, 0, 3);
  for (Tick t = 0; t < 13; ++t) EXPECT_EQ(dut_.candidates_due(t), t % 4 == 0) << t;
}

}  // namespace
}  // namespace usar::controller
