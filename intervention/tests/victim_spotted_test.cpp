// victim_spotted recogniser: unlabelled objects of interest, registry labels, range, staleness.
#include <gtest/gtest.h>

#include "intervention/core/recognisers/victim_spotted.h"
#include "intervention/tests/recording.h"

namespace usar::intervention {
namespace {

using test::config_of;
using test::replay;
using test::Sequence;

ObjectOfInterest object(double x, double y, double range) {
  ObjectOfInterest o;
  o.position = Vec2(x, y);
  o.range = range;
  o.bearing = 0.3;
  o.sightings = 4;
  return o;
}

// The robot parked; from `from` on its victim schema reports `objects`.
test::Replay run(const RecogniserConfig& cfg, std::vector<ObjectOfInterest> objects, int cycles = 40, int from = 5,
                 std::map<std::uint32_t, LabelledVictim> registry = {}, int label_at = -1, bool stale = false) {
  Sequence s;
  s.repeat(cycles, {0.0, 0.0}, {0.0, 0.0});
  return replay(
      cfg, s.cycles(), 5,
      [&](std::size_t i, PerceptionMemory& m, SharedKnowledge& k) {
        if (static_cast<int>(i) >= from) {
          m.objects_of_interest = objects;
          m.has_objects = true;
          m.objects_stamp = stale ? m.newest().stamp - SimTime::from_seconds(2) : m.newest().stamp;
        }
        if (label_at >= 0 && static_cast<int>(i) >= label_at) k.registry = registry;
      });
}

TEST(VictimSpotted, AnUnlabelledObjectOfInterestRaisesWithWhereItIsAndHowFar) {
  const auto r = run(config_of("victim_spotted"), {object(4.25, 7.9, 3.44), object(1.0, 1.0, 6.0)});
  ASSERT_EQ(r.of(AlertEventKind::kRaised).size(), 1u);
  const Alert& a = r.of(AlertEventKind::kRaised)[0]->alert;
  EXPECT_EQ(a.raised_tick, 6u) << "two cycles (raise_after_cycles = 2)";
  EXPECT_EQ(a.severity, Severity::kInfo);
  EXPECT_NE(a.message.find("at (4.3, 7.9), 3.4 m away"), std::string::npos) << a.message;
  EXPECT_NE(a.message.find("and 1 more"), std::string::npos) << a.message;
  auto value = [&](const std::string& n) -> double {
    for (const auto& e : a.evidence)
      if (e.name == n) return e.value;
    return NAN;
  };
  EXPECT_DOUBLE_EQ(value("x_m"), 4.25);
  EXPECT_DOUBLE_EQ(value("range_m"), 3.44);
  EXPECT_DOUBLE_EQ(value("unlabelled"), 2.0);
}

TEST(VictimSpotted, ALabelCoversTheObjectAndTheAlertClearsWithHysteresis) {
  std::map<std::uint32_t, LabelledVictim> registry{{3, {3, Vec2(4.1, 7.8), VictimLabel::kReal}}};
  const auto r = run(config_of("victim_spotted"), {object(4.25, 7.9, 3.44)}, 60, 5, registry, 20);
  ASSERT_EQ(r.of(AlertEventKind::kRaised).size(), 1u);
  ASSERT_EQ(r.of(AlertEventKind::kResolved).size(), 1u);
  EXPECT_NEAR(r.of(AlertEventKind::kResolved)[0]->at.seconds(), 3.9, 1e-9) << "labelled at 2.0 s + 20 cycles";
  // Labelled from the start: never raised.
  EXPECT_EQ(run(config_of("victim_spotted"), {object(4.25, 7.9, 3.44)}, 40, 5, registry, 0).active_count(), 0);
}

TEST(VictimSpotted, NearMissesAreQuiet) {
  const auto cfg = config_of("victim_spotted");
  EXPECT_EQ(run(cfg, {object(9, 9, 8.5)}).active_count(), 0) << "beyond max_range_m";
  EXPECT_EQ(run(cfg, {object(1, 1, 2)}, 40, 5, {}, -1, true).active_count(), 0) << "a stale candidate list";
  EXPECT_EQ(run(cfg, {}).active_count(), 0) << "nothing seen";
  // A label far from the object (a different victim) does not cover it; an unknown label is no label.
  std::map<std::uint32_t, LabelledVictim> far{{3, {3, Vec2(6.0, 7.9), VictimLabel::kNegative}}};
  EXPECT_GT(run(cfg, {object(4.25, 7.9, 3.44)}, 40, 5, far, 0).active_count(), 0);
  std::map<std::uint32_t, LabelledVictim> unknown{{3, {3, Vec2(4.25, 7.9), VictimLabel::kUnknown}}};
  EXPECT_GT(run(cfg, {object(4.25, 7.9, 3.44)}, 40, 5, unknown, 0).active_count(), 0);
}

TEST(VictimSpotted, InvalidCandidatesAreIgnored) {
  EXPECT_EQ(run(config_of("victim_spotted"), {object(NAN, 1, 2), object(1, 1, NAN)}).active_count(), 0);
}

}  // namespace
}  // namespace usar::intervention
