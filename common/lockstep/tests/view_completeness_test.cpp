// The simulated operator decides at tick d only on a view complete through d.
#include "common/lockstep/view_completeness.h"

#include <gtest/gtest.h>

namespace usar::lockstep {
namespace {

TEST(ViewCompleteness, NeedsEveryRobotsStatusAndMapTheAttendedCameraTheRegistryAndTheAlerts) {
  ViewCompleteness v({"r1", "r2"}, 5, 2);
  auto all_but = [&](const std::string& what) {
    const std::string m = v.missing(10, "r2");
    EXPECT_FALSE(v.complete(10, "r2"));
    EXPECT_NE(m.find(what), std::string::npos) << m;
  };
  all_but("r1 status of tick 10");
  v.on_status("r1", 10, 4);
  v.on_status("r2", 5, 0);
  all_but("r2 status of tick 10");
  v.on_status("r2", 10, 0);
  all_but("r1 map update 4");  // r1's status says its last map update by tick 10 is number 4
  v.on_map("r1", 3);
  all_but("r1 map update 4");
  v.on_map("r1", 4);
  all_but("r2 camera frame of tick 10");
  v.on_frame("r1", 10);
  all_but("r2 camera frame of tick 10");  // only the attended robot's camera counts
  v.on_frame("r2", 10);
  all_but("victim registry through tick 10");
  v.registry().on_progress(10, 7);  // decided through 10, its last record numbered 7
  all_but("victim registry through tick 10");
  v.registry().on_record(7);
  all_but("alerts through tick 10");
  v.alerts().on_progress(10, 0);  // no alert yet
  EXPECT_TRUE(v.complete(10, "r2")) << v.missing(10, "r2");
  EXPECT_TRUE(v.missing(10, "r2").empty());
  EXPECT_TRUE(v.complete(10, "")) << "no camera to watch";
  EXPECT_FALSE(v.complete(15, "r2"));
  v.set_wait_for_alerts(false);
  v.alerts().on_progress(9, 3);
  EXPECT_TRUE(v.complete(10, "r2")) << "alerts left out";
}

// Statuses go out every status_every ticks and candidates every candidates_every: at a decision
// tick between them, the last of each by that tick is what counts.
TEST(ViewCompleteness, BetweenPublishingTicksTheLastOneBeforeCounts) {
  ViewCompleteness v({"r1"}, 5, 2);
  v.set_wait_for_alerts(false);
  v.on_status("r1", 5, 0);
  v.on_frame("r1", 7);
  v.registry().on_progress(6, 0);
  EXPECT_TRUE(v.complete(7, "r1")) << v.missing(7, "r1");
  EXPECT_FALSE(v.complete(8, "r1")) << "the registry must be decided through tick 8";
}

TEST(ViewCompleteness, TheTeamComesWithTheWorld) {
  ViewCompleteness v({}, 1, 1);
  v.set_wait_for_alerts(false);
  v.registry().on_progress(3, 0);
  EXPECT_TRUE(v.complete(3, "")) << "no team known yet: nothing of it to wait for";
  v.set_robots({"r1"});
  EXPECT_EQ(v.missing(3, ""), "r1 status of tick 3");
  v.on_status("r1", 3, 0);
  EXPECT_TRUE(v.complete(3, ""));
}

}  // namespace
}  // namespace usar::lockstep
