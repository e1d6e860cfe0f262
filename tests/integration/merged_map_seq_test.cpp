// The bridge's merged map over DDS keeps map.idl's promise "seq: +1 per sample;
// a gap means resync": quiet periods (no changed cells, nothing published) do
// not consume sequence numbers, so a consumer (the console) that sees a gap has
// really lost a sample.
#include <gtest/gtest.h>
#include <usar_idl/fleetPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/mapPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>

#include <algorithm>
#include <vector>

#include "common/dds/endpoint.h"
#include "system/profile/profile.h"
#include "tests/support/observer.h"
#include "tests/support/process.h"

namespace usar {
namespace {

namespace msg = usar_msgs::msg::dds_;
using testing::All;
using testing::kEventDeadline;
using testing::Process;
using testing::wait_until;
using namespace std::chrono_literals;

TEST(MergedMapSeq, ConsecutiveAcrossQuietPeriods) {
  std::vector<std::string> common{"--profile", "default"};
  for (const auto& o : testing::port_overrides()) common.push_back(o);
  Process bridge("mmseq_bridge", "usar_bridge", common);
  const Profile profile = load_profile("default");
  dds::Participant p(profile.dds, profile.qos, profile.time_scale(), "mmseq_test");
  All<msg::MapUpdate_PubSubType> merged(p, dds::topic::kMergedMap);
  // The bridge's periodic thread publishes its fleet state at 2 Hz (hmi.fleet_rate_hz) and the
  // merged map at 5 Hz when something changed: fleet states show its periods going by.
  All<msg::FleetState_PubSubType> fleet(p, dds::topic::kFleet);
  dds::Writer<msg::MapUpdate_PubSubType> robot_map(p, dds::topic::kMapUpdates);
  ASSERT_TRUE(wait_until([&] { return robot_map.matched() > 0 && merged.matched() > 0 && fleet.matched() > 0; },
                         kEventDeadline))
      << bridge.output();

  msg::MapUpdate_ u;
  u.source("robot_1");
  u.info().resolution(0.02f);
  u.info().width(100);
  u.info().height(100);
  constexpr int kUpdates = 5;
  auto has_cell = [](std::uint32_t cell) {
    return [cell](const msg::MapUpdate_& s) {
      return std::find(s.cells().begin(), s.cells().end(), cell) != s.cells().end();
    };
  };
  for (int k = 0; k < kUpdates; ++k) {
    u.tick(static_cast<std::uint64_t>(k));
    u.seq(static_cast<std::uint32_t>(k));
    u.cells({static_cast<std::uint32_t>(k)});
    u.values({21});
    robot_map.write(u);
    // The bridge merged it and published it; then several of its 200 ms map periods go by with
    // nothing new: three fleet states after that sample are at least ten periodic iterations
    // (four map periods), and any sample those periods wrote came before the third.
    ASSERT_TRUE(merged.wait_for(has_cell(static_cast<std::uint32_t>(k)))) << "cell " << k << "\n" << bridge.output();
    const std::size_t fleets = fleet.size();
    ASSERT_TRUE(wait_until([&] { return fleet.size() >= fleets + 3; }, kEventDeadline)) << bridge.output();
  }
  const auto got = merged.get();
  ASSERT_GE(got.size(), static_cast<std::size_t>(kUpdates));
  for (std::size_t i = 1; i < got.size(); ++i) {
    EXPECT_EQ(got[i].seq(), got[i - 1].seq() + 1) << "sample " << i << " of " << got.size();
    EXPECT_EQ(got[i].source(), "merged");
  }
}

// The fleet's searched area over DDS (rt/usar/searched_area): the bridge sweeps a robot's camera
// wedge from its status over the world's arena, occluded by the merged map's cells.
TEST(SearchedAreaTopic, TheBridgePublishesWhatARobotsCameraSweptBehindNoWall) {
  std::vector<std::string> common{"--profile", "default"};
  for (const auto& o : testing::port_overrides()) common.push_back(o);
  Process bridge("searched_bridge", "usar_bridge", common);
  const Profile profile = load_profile("default");
  dds::Participant p(profile.dds, profile.qos, profile.time_scale(), "searched_test");
  All<msg::MapUpdate_PubSubType> searched(p, dds::topic::kSearchedArea);
  dds::Writer<msg::WorldInfo_PubSubType> world(p, dds::topic::kWorldInfo);
  dds::Writer<msg::RobotStatus_PubSubType> status(p, dds::topic::kStatus);
  dds::Writer<msg::MapUpdate_PubSubType> robot_map(p, dds::topic::kMapUpdates);
  ASSERT_TRUE(wait_until([&] { return world.matched() > 0 && status.matched() > 0 && robot_map.matched() > 0 &&
                                      searched.matched() > 0; },
                         kEventDeadline))
      << bridge.output();
  msg::WorldInfo_ w;
  w.width(10.0);
  w.height(10.0);
  msg::RobotInfo_ ri;
  ri.robot_id("robot_1");
  w.robots({ri});
  world.write(w);
  // A wall 1 m ahead of the robot, above its axis: it hides the cells behind it, not those below.
  msg::MapUpdate_ u;
  u.source("robot_1");
  u.info().resolution(0.1f);
  u.info().width(100);
  u.info().height(100);
  u.tick(1);
  u.seq(0);
  u.full_snapshot(true);
  for (int y = 52; y <= 70; ++y) {
    u.cells().push_back(static_cast<std::uint32_t>(y * 100 + 60));
    u.values().push_back(21);
  }
  robot_map.write(u);
  msg::RobotStatus_ s;
  s.robot_id("robot_1");
  s.tick(1);
  s.pose().x(5.0);
  s.pose().y(5.0);
  s.pose().theta(0.3);  // looking a little up, past the wall's lower end and at it
  // The layer: 0.2 m cells over the 10 m arena (hmi.searched.cell_m); cell (x, y) is y * 50 + x.
  auto cell = [](double x, double y) { return static_cast<std::uint32_t>(static_cast<int>(y / 0.2) * 50 + static_cast<int>(x / 0.2)); };
  auto searched_cell = [&](std::uint32_t c) {
    for (const auto& m : searched.get())
      if (std::find(m.cells().begin(), m.cells().end(), c) != m.cells().end()) return true;
    return false;
  };
  const std::uint32_t open = cell(7.3, 5.1), hidden = cell(7.5, 6.3), wall = cell(6.05, 5.9);
  ASSERT_TRUE(wait_until([&] {
    status.write(s);  // statuses come at 10 Hz; the bridge looks at its 5 Hz map period
    return searched_cell(open) && searched_cell(wall);
  }, kEventDeadline)) << searched.size() << " searched-area samples\n" << bridge.output();
  EXPECT_FALSE(searched_cell(hidden)) << "behind the wall";
  const auto got = searched.get();
  EXPECT_TRUE(got.front().full_snapshot()) << "a new layer starts with a snapshot";
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].source(), "searched");
    EXPECT_EQ(got[i].info().width(), 50u);
    if (i > 0) {
      EXPECT_EQ(got[i].seq(), got[i - 1].seq() + 1);
    }
  }
}

}  // namespace
}  // namespace usar
