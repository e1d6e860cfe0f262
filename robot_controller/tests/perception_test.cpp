// The perceptual schemas (thesis 4.5.1, 3.4.1): obstacles, victims, landmarks.
#include <gtest/gtest.h>

#include <cmath>

#include "robot_controller/core/perception/landmarks.h"
#include "robot_controller/core/perception/obstacles.h"
#include "robot_controller/core/perception/victims.h"

namespace usar::controller {
namespace {

Blob blob(BlobColour c, double bearing, double range) {
  Blob b;
  b.colour = c;
  b.bearing = bearing;
  b.range = range;
  return b;
}

SimTime at(double s) { return SimTime::from_seconds(s); }

TEST(Obstacles, EveryValidReturnWithRangeAndBearing) {
  LaserScan s;
  s.angle_min = -kPi / 2;
  s.angle_increment = kPi / 4;
  s.range_min = 0.05;
  s.range_max = 8.0;
  const float inf = std::numeric_limits<float>::infinity();
  s.ranges = {1.0f, inf, std::nanf(""), -1.0f, 0.01f};
  ObstaclesSchema o;
  o.update(s);
  ASSERT_EQ(o.returns().size(), 1u);
  EXPECT_NEAR(o.returns()[0].range, 1.0, 1e-6);
  EXPECT_NEAR(o.returns()[0].bearing, -kPi / 2, 1e-9);
  EXPECT_NEAR(o.returns()[0].x(), 0.0, 1e-6);
  EXPECT_NEAR(o.returns()[0].y(), -1.0, 1e-6);
  EXPECT_EQ(o.invalid_beams(), 3);  // NaN, negative, below range_min; +inf is "no return", not invalid
  EXPECT_NEAR(o.nearest(), 1.0, 1e-6);
  EXPECT_NEAR(o.beam_weight(), 90.0, 1e-9);  // 45 deg spacing / 0.5 deg
  s.ranges = {inf, inf, inf, inf, inf};
  o.update(s);
  EXPECT_TRUE(o.returns().empty());
  EXPECT_TRUE(std::isinf(o.nearest()));
}

PerceptionConfig perception_config() { return PerceptionConfig{}; }  // 3 m / 1 m / 0.3 m

TEST(Victims, BeyondOneMetreEveryVictimIsAnUnknownObjectOfInterestInTheWorldFrame) {
  VictimsSchema v(perception_config());
  const Pose2D pose{2.0, 3.0, kPi / 2};  // facing +y
  // Green at 2.5 m: the camera shows the true colour (within 3 m) but the robot cannot tell yet.
  v.update(pose, {blob(BlobColour::kGreen, 0.0, 2.5), blob(BlobColour::kAmbiguous, kPi / 4, 5.0)}, at(1));
  ASSERT_EQ(v.tracked().size(), 2u);
  const TrackedVictim& a = v.tracked()[0];
  EXPECT_NEAR(a.position.x(), 2.0, 1e-9);
  EXPECT_NEAR(a.position.y(), 5.5, 1e-9);
  EXPECT_EQ(a.classified, VictimClass::kUnknown);
  EXPECT_TRUE(a.of_interest());
  const TrackedVictim& b = v.tracked()[1];
  EXPECT_NEAR(b.position.x(), 2.0 - 5.0 * std::sin(kPi / 4), 1e-9);
  EXPECT_NEAR(b.position.y(), 3.0 + 5.0 * std::cos(kPi / 4), 1e-9);
  EXPECT_EQ(v.seen_now(), 2);
}

TEST(Victims, WithinOneMetreGreenIsRealAndBlueIsNegative) {
  VictimsSchema v(perception_config());
  const Pose2D pose{0, 0, 0};
  v.update(pose, {blob(BlobColour::kGreen, 0.0, 1.0), blob(BlobColour::kBlue, 1.0, 0.8)}, at(1));
  ASSERT_EQ(v.tracked().size(), 2u);
  EXPECT_EQ(v.tracked()[0].classified, VictimClass::kReal);
  EXPECT_NEAR(v.tracked()[0].classified_range, 1.0, 1e-9);
  EXPECT_EQ(v.tracked()[1].classified, VictimClass::kNegative);
  EXPECT_FALSE(v.tracked()[0].of_interest());
  // An ambiguous blob within 1 m (a sensor that never shows colours) cannot be classified.
  VictimsSchema w(perception_config());
  w.update(pose, {blob(BlobColour::kAmbiguous, 0.0, 0.5)}, at(1));
  EXPECT_EQ(w.tracked()[0].classified, VictimClass::kUnknown);
}

TEST(Victims, ColoursBeyondTheIdentificationRangeAreNeverTrusted) {
  PerceptionConfig c;
  c.identify_range_m = 0.8;  // a sensor configuration where the robot's classify range exceeds it
  c.classify_range_m = 0.8;
  VictimsSchema v(c);
  v.update({0, 0, 0}, {blob(BlobColour::kGreen, 0.0, 0.9)}, at(1));
  EXPECT_EQ(v.tracked()[0].classified, VictimClass::kUnknown);
}

TEST(Victims, SightingsWithinTheDuplicateThresholdAreOneVictim) {
  VictimsSchema v(perception_config());
  v.update({0, 0, 0}, {blob(BlobColour::kAmbiguous, 0.0, 4.0)}, at(1));
  v.update({0.5, 0, 0}, {blob(BlobColour::kAmbiguous, 0.0, 3.6)}, at(1.1));    // 0.1 m from the first estimate
  v.update({0.5, 0, 0}, {blob(BlobColour::kAmbiguous, 0.05, 3.5)}, at(1.2));   // two victims close together are one
  ASSERT_EQ(v.tracked().size(), 1u);
  EXPECT_EQ(v.tracked()[0].sightings, 3u);
  EXPECT_NEAR(v.tracked()[0].position.x(), 4.03, 0.05);
  v.update({0, 0, 0}, {blob(BlobColour::kAmbiguous, 0.0, 4.5)}, at(2));  // 0.45 m away: a second victim
  EXPECT_EQ(v.tracked().size(), 2u);
  // Red blobs are robots, not victims; NaN blobs are skipped.
  v.update({0, 0, 0}, {blob(BlobColour::kRed, 0.0, 2.0), blob(BlobColour::kGreen, std::nan(""), 1.0)}, at(3));
  EXPECT_EQ(v.tracked().size(), 2u);
}

TEST(Victims, MemoryIsFixedAndOverflowIsCounted) {
  PerceptionConfig c;
  c.max_victims = 2;
  VictimsSchema v(c);
  v.update({0, 0, 0}, {blob(BlobColour::kAmbiguous, 0.0, 2.0), blob(BlobColour::kAmbiguous, 0.5, 2.0),
                       blob(BlobColour::kAmbiguous, -0.5, 2.0)},
           at(1));
  EXPECT_EQ(v.tracked().size(), 2u);
  EXPECT_EQ(v.dropped(), 1u);
}

TEST(Victims, ARegistryLabelIdentifiesAVictimSeenBeforeOrAfter) {
  VictimsSchema v(perception_config());
  v.update({0, 0, 0}, {blob(BlobColour::kAmbiguous, 0.0, 4.0)}, at(1));
  v.apply_registry({7, {4.1, 0.1}, VictimClass::kNegative});
  EXPECT_EQ(v.tracked()[0].label, VictimClass::kNegative);
  EXPECT_EQ(v.tracked()[0].registry_id, 7u);
  EXPECT_FALSE(v.tracked()[0].of_interest());
  // Labelled before this robot ever saw it.
  v.apply_registry({8, {0.0, 5.0}, VictimClass::kReal});
  v.update({0, 0, kPi / 2}, {blob(BlobColour::kAmbiguous, 0.0, 5.02)}, at(2));
  ASSERT_EQ(v.tracked().size(), 2u);
  EXPECT_EQ(v.tracked()[1].label, VictimClass::kReal);
  EXPECT_EQ(v.nearest_of_interest({0, 0, 0}, at(2), 5.0), nullptr);
  // An unlabelled registry entry only links the id.
  v.update({0, 0, 0}, {blob(BlobColour::kAmbiguous, -kPi / 2, 3.0)}, at(3));
  v.apply_registry({9, {0.0, -3.0}, VictimClass::kUnknown});
  EXPECT_EQ(v.tracked()[2].registry_id, 9u);
  EXPECT_TRUE(v.tracked()[2].of_interest());
}

TEST(Victims, NearestObjectOfInterestSkipsOldGivenUpAndIdentified) {
  VictimsSchema v(perception_config());
  v.update({0, 0, 0}, {blob(BlobColour::kAmbiguous, 0.0, 2.0), blob(BlobColour::kAmbiguous, 0.3, 4.0)}, at(0));
  ASSERT_NE(v.nearest_of_interest({0, 0, 0}, at(1), 5.0), nullptr);
  EXPECT_EQ(v.nearest_of_interest({0, 0, 0}, at(1), 5.0)->id, v.tracked()[0].id);
  EXPECT_EQ(v.nearest_of_interest({0, 0, 0}, at(6), 5.0), nullptr);  // not seen for 6 s
  v.give_up(v.tracked()[0].id);
  EXPECT_EQ(v.nearest_of_interest({0, 0, 0}, at(1), 5.0)->id, v.tracked()[1].id);
}

TEST(Landmarks, CountVisitsAndRememberWhenLastSeen) {
  PerceptionConfig c;
  c.landmark_revisit_s = 2.0;
  LandmarksSchema l(c);
  for (int k = 0; k < 30; ++k) l.update({{5, 0.1, 1.0}}, at(0.1 * k));  // 3 s parked in front of beacon 5: one visit
  ASSERT_NE(l.find(5), nullptr);
  EXPECT_EQ(l.find(5)->visits, 1u);
  EXPECT_EQ(l.find(5)->sightings, 30u);
  EXPECT_NEAR(l.age(5, at(4.0)), 4.0 - 2.9, 1e-9);
  l.update({{5, 0.0, 1.5}, {6, 0.2, 1.8}}, at(10.0));  // came back after 7 s: a second visit
  EXPECT_EQ(l.find(5)->visits, 2u);
  EXPECT_EQ(l.find(6)->visits, 1u);
  EXPECT_EQ(l.find(5)->first_seen, at(0));
  EXPECT_EQ(l.find(5)->last_seen, at(10.0));
  EXPECT_LT(l.age(99, at(10.0)), 0.0);  // never seen
  l.update({{5, 0.0, 1.5}, {5, 0.0, 1.5}}, at(10.1));  // read twice in one cycle counts once
  EXPECT_EQ(l.find(5)->sightings, 32u);
}

}  // namespace
}  // namespace usar::controller
