// The bridge's merged map over DDS keeps map.idl's promise "seq: +1 per sample;
// a gap means resync": quiet periods (no changed cells, nothing published) do
// not consume sequence numbers, so a consumer (the console) that sees a gap has
// really lost a sample.
#include <gtest/gtest.h>
#include <usar_idl/mapPubSubTypes.h>

#include <algorithm>
#include <mutex>
#include <thread>
#include <vector>

#include "common/dds/endpoint.h"
#include "system/profile/profile.h"
#include "tests/support/process.h"

namespace usar {
namespace {

namespace msg = usar_msgs::msg::dds_;
using testing::Process;
using testing::wait_until;
using namespace std::chrono_literals;

TEST(MergedMapSeq, ConsecutiveAcrossQuietPeriods) {
  std::vector<std::string> common{"--profile", "default"};
  for (const auto& o : testing::port_overrides()) common.push_back(o);
  Process bridge("mmseq_bridge", "usar_bridge", common);
  const Profile profile = load_profile("default");
  dds::Participant p(profile.dds, profile.qos, profile.time_scale(), "mmseq_test");
  std::mutex m;
  std::vector<msg::MapUpdate_> got;
  dds::Reader<msg::MapUpdate_PubSubType>::Options o;
  o.on_sample = [&](const msg::MapUpdate_& u, const auto&) {
    std::lock_guard<std::mutex> l(m);
    got.push_back(u);
  };
  dds::Reader<msg::MapUpdate_PubSubType> merged(p, dds::topic::kMergedMap, o);
  dds::Writer<msg::MapUpdate_PubSubType> robot_map(p, dds::topic::kMapUpdates);
  ASSERT_TRUE(wait_until([&] { return robot_map.matched() > 0; }, 20s)) << bridge.output();
  std::this_thread::sleep_for(500ms);

  msg::MapUpdate_ u;
  u.source("robot_1");
  u.info().resolution(0.02f);
  u.info().width(100);
  u.info().height(100);
  constexpr int kUpdates = 5;
  for (int k = 0; k < kUpdates; ++k) {
    u.tick(static_cast<std::uint64_t>(k));
    u.seq(static_cast<std::uint32_t>(k));
    u.cells({static_cast<std::uint32_t>(k)});
    u.values({21});
    robot_map.write(u);
    std::this_thread::sleep_for(700ms);  // several of the bridge's 200 ms map periods with nothing new
  }
  auto cells_seen = [&] {
    std::lock_guard<std::mutex> l(m);
    std::vector<bool> seen(kUpdates, false);
    for (const auto& s : got)
      for (std::uint32_t c : s.cells())
        if (c < kUpdates) seen[c] = true;
    return std::count(seen.begin(), seen.end(), true) == kUpdates;
  };
  ASSERT_TRUE(wait_until(cells_seen, 10s)) << bridge.output();
  std::lock_guard<std::mutex> l(m);
  ASSERT_GE(got.size(), static_cast<std::size_t>(kUpdates));
  for (std::size_t i = 1; i < got.size(); ++i) {
    EXPECT_EQ(got[i].seq(), got[i - 1].seq() + 1) << "sample " << i << " of " << got.size();
    EXPECT_EQ(got[i].source(), "merged");
  }
}

}  // namespace
}  // namespace usar
