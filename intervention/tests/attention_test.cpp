// Attention states: precedence and the top alert.
#include <gtest/gtest.h>

#include "intervention/core/attention.h"

namespace usar::intervention {
namespace {

Alert alert(std::uint64_t id, const std::string& kind, Severity s, AlertState st = AlertState::kRaised) {
  Alert a;
  a.id = id;
  a.robot_id = "robot_1";
  a.kind = kind;
  a.recogniser = kind;
  a.severity = s;
  a.state = st;
  a.message = kind + " #" + std::to_string(id);
  return a;
}

TEST(Attention, OkWithoutAlerts) {
  const auto s = assess_attention("robot_1", {}, true, false, SimTime::from_seconds(3));
  EXPECT_EQ(s.level, AttentionLevel::kOk);
  EXPECT_EQ(s.open_alerts, 0u);
  EXPECT_EQ(s.top_alert_id, 0u);
  EXPECT_EQ(s.stamp, SimTime::from_seconds(3));
}

TEST(Attention, NeedsAttentionShowsTheMostSevereThenLongestWaitingAlert) {
  const Alert a = alert(3, "victim_spotted", Severity::kInfo);
  const Alert b = alert(5, "stuck", Severity::kWarning, AlertState::kAcknowledged);
  const Alert c = alert(4, "confused", Severity::kWarning);
  const Alert gone = alert(1, "safe_stop", Severity::kCritical, AlertState::kResolved);
  const auto s = assess_attention("robot_1", {&a, &b, &c, &gone}, true, false, SimTime{});
  EXPECT_EQ(s.level, AttentionLevel::kNeedsAttention);
  EXPECT_EQ(s.open_alerts, 3u) << "acknowledged alerts are still open; resolved ones are not";
  EXPECT_EQ(s.top_alert_id, 4u);
  EXPECT_EQ(s.top_severity, Severity::kWarning);
  EXPECT_EQ(s.message, "confused #4");
}

TEST(Attention, OperatorInControlOutranksAlertsAndOfflineOutranksEverything) {
  const Alert a = alert(3, "stuck", Severity::kWarning);
  auto s = assess_attention("robot_1", {&a}, true, true, SimTime{});
  EXPECT_EQ(s.level, AttentionLevel::kOperatorInControl);
  EXPECT_NE(s.message.find("stuck #3"), std::string::npos) << s.message;
  s = assess_attention("robot_1", {&a}, false, true, SimTime{});
  EXPECT_EQ(s.level, AttentionLevel::kOffline) << "liveliness lost";
  const Alert off = alert(6, "controller_offline", Severity::kCritical);
  s = assess_attention("robot_1", {&a, &off}, true, true, SimTime{});
  EXPECT_EQ(s.level, AttentionLevel::kOffline);
  EXPECT_EQ(s.message, "controller_offline #6");
  EXPECT_TRUE(s.same_as(assess_attention("robot_1", {&a, &off}, true, true, SimTime::from_seconds(9))))
      << "the stamp alone is no change";
}

}  // namespace
}  // namespace usar::intervention
