// The bridge's merged map over DDS keeps map.idl's promise "seq: +1 per sample;
// a gap means resync": quiet periods (no changed cells, nothing published) do
// not consume sequence numbers, so a consumer (the console) that sees a gap has
// really lost a sample.
#include <gtest/gtest.h>
#include <usar_idl/fleetPubSubTypes.h>
#include <usar_idl/mapPubSubTypes.h>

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

}  // namespace
}  // namespace usar
