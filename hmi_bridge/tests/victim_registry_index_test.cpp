// The victim registry indexes its records by a grid (a batch costs O(candidates), not
// O(candidates x records)); its decisions must be those of the linear scan it replaced
// (linear_victim_registry.h), in the same order: the same ids, the same merges, the same
// positions to the bit, labels and revisions, after every batch, on generated inputs: a fleet
// sighting victims with noise around the merge distance, candidates exactly at the merge
// distance, ties between equally near records, candidates and records far out or not finite,
// operator labels and restores in between.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "hmi_bridge/core/victim_registry.h"
#include "hmi_bridge/tests/linear_victim_registry.h"

namespace usar::bridge {
namespace {

std::string describe(const VictimRecord& r) {
  std::ostringstream o;
  o.precision(17);
  o << "#" << r.id << " (" << r.position.x() << ", " << r.position.y() << ") label " << static_cast<int>(r.label)
    << " " << r.label_source << "/" << r.labelled_by << " seen " << r.sightings << " first " << r.first_seen_by << "@"
    << r.first_seen.ns << " labelled@" << r.labelled_at.ns << " rev " << r.revision;
  return o.str();
}

bool same_bits(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

/// Both registries hold the same records, field for field (positions to the bit).
::testing::AssertionResult same_records(const VictimRegistry& dut, const test::LinearVictimRegistry& ref) {
  if (dut.records().size() != ref.records().size())
    return ::testing::AssertionFailure() << dut.records().size() << " records, the linear scan has " << ref.records().size();
  if (dut.revision() != ref.revision())
    return ::testing::AssertionFailure() << "revision " << dut.revision() << ", the linear scan's " << ref.revision();
  auto a = dut.records().begin();
  for (const auto& [id, b] : ref.records()) {
    const VictimRecord& r = (a++)->second;
    if (r.id != b.id || !same_bits(r.position.x(), b.position.x()) || !same_bits(r.position.y(), b.position.y()) ||
        r.label != b.label || r.label_source != b.label_source || r.labelled_by != b.labelled_by ||
        r.first_seen_by != b.first_seen_by || r.first_seen != b.first_seen || r.labelled_at != b.labelled_at ||
        r.sightings != b.sightings || r.revision != b.revision)
      return ::testing::AssertionFailure() << describe(r) << "\n  the linear scan: " << describe(b);
  }
  return ::testing::AssertionSuccess();
}

/// Runs the same batches through both and compares after each.
class Twins {
 public:
  explicit Twins(double merge) : dut_(merge), ref_(merge) {}

  ::testing::AssertionResult batch(const std::string& robot, const std::vector<Candidate>& cs, SimTime now) {
    const auto got = dut_.on_candidates(robot, cs, now);
    const auto want = ref_.on_candidates(robot, cs, now);
    if (got != want) {
      std::ostringstream o;
      o << "changed ids differ: got";
      for (auto id : got) o << " " << id;
      o << ", the linear scan";
      for (auto id : want) o << " " << id;
      return ::testing::AssertionFailure() << o.str();
    }
    return same_records(dut_, ref_);
  }
  ::testing::AssertionResult label(std::uint32_t id, VictimLabel l, SimTime now) {
    if (dut_.label(id, l, "op", now) != ref_.label(id, l, "op", now))
      return ::testing::AssertionFailure() << "label " << id << " answered differently";
    return same_records(dut_, ref_);
  }
  /// Both restored from the reference's records (as from the journal after a restart).
  ::testing::AssertionResult restore() {
    std::vector<VictimRecord> rs;
    for (const auto& [id, r] : ref_.records()) rs.push_back(r);
    dut_.restore(rs);
    ref_.restore(rs);
    return same_records(dut_, ref_);
  }
  const VictimRegistry& dut() const { return dut_; }
  VictimRegistry& dut() { return dut_; }

 private:
  VictimRegistry dut_;
  test::LinearVictimRegistry ref_;
};

VictimLabel random_label(std::mt19937& rng) {
  const int k = std::uniform_int_distribution<int>(0, 9)(rng);
  return k == 0 ? VictimLabel::kReal : k == 1 ? VictimLabel::kNegative : VictimLabel::kUnknown;
}

// A fleet's sightings: victims in an arena, each batch one robot's candidates near some of them
// with noise of the order of the merge distance (so sightings merge, split into new records, and
// land between records), now and then a label or a restart.
void fleet_sweep(double merge, double arena_m, int victims, int batches, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> in_arena(0.0, arena_m);
  std::vector<Vec2> truth;
  for (int i = 0; i < victims; ++i) truth.emplace_back(in_arena(rng), in_arena(rng));
  std::normal_distribution<double> noise(0.0, std::max(merge, 0.05) * 0.7);
  std::uniform_int_distribution<int> pick(0, victims - 1), count(0, 8), robot(1, 30);
  Twins twins(merge);
  for (int b = 0; b < batches; ++b) {
    std::vector<Candidate> cs;
    const int n = count(rng);
    for (int i = 0; i < n; ++i) {
      const Vec2& v = truth[static_cast<std::size_t>(pick(rng))];
      cs.push_back({Vec2(v.x() + noise(rng), v.y() + noise(rng)), random_label(rng)});
    }
    const SimTime now = SimTime::from_ms(100 * b);
    ASSERT_TRUE(twins.batch("robot_" + std::to_string(robot(rng)), cs, now))
        << "merge " << merge << ", seed " << seed << ", batch " << b;
    if (b % 97 == 0 && !twins.dut().records().empty()) {
      const auto id = static_cast<std::uint32_t>(std::uniform_int_distribution<std::size_t>(1, twins.dut().records().size() + 2)(rng));
      ASSERT_TRUE(twins.label(id, random_label(rng), now)) << "batch " << b;
    }
    if (b % 499 == 250) {
      ASSERT_TRUE(twins.restore()) << "batch " << b;
    }
  }
  EXPECT_GT(twins.dut().records().size(), 1u);
}

TEST(VictimRegistryIndex, AFleetsSightingsGiveTheLinearScansDecisions) {
  fleet_sweep(0.5, 40.0, 60, 3000, 1);       // the default merge distance, a small arena
  fleet_sweep(0.5, 200.0, 2000, 3000, 2);    // fleet scale: many records, most never near
  fleet_sweep(2.0, 30.0, 100, 2000, 3);      // merge distance above the grid's minimum cell
  fleet_sweep(0.1, 10.0, 200, 2000, 4);      // below it (cells of 0.25 m)
  fleet_sweep(0.0, 5.0, 20, 1000, 5);        // 0: only a candidate at a record's very position merges
  fleet_sweep(10.0, 100.0, 50, 1000, 6);     // the largest allowed
}

TEST(VictimRegistryIndex, CandidatesAtExactlyTheMergeDistanceAndTiesDecideAsTheLinearScan) {
  for (double merge : {0.5, 0.25, 1.0, 0.3}) {
    Twins twins(merge);
    const SimTime t = SimTime::from_seconds(1);
    ASSERT_TRUE(twins.batch("robot_1", {{Vec2(0, 0), VictimLabel::kUnknown}}, t));
    // Exactly at the merge distance on each axis and diagonally, each side of a cell boundary.
    for (const Vec2& d : {Vec2(merge, 0), Vec2(-merge, 0), Vec2(0, merge), Vec2(0, -merge),
                          Vec2(merge * std::sqrt(0.5), merge * std::sqrt(0.5)),
                          Vec2(std::nextafter(merge, 10.0), 0), Vec2(std::nextafter(merge, 0.0), 0)})
      ASSERT_TRUE(twins.batch("robot_2", {{d, VictimLabel::kUnknown}}, t)) << merge << " at (" << d.x() << ", " << d.y() << ")";
    // Two records 1.5 merge apart and a candidate half way: equally near both.
    Twins tie(merge);
    ASSERT_TRUE(tie.batch("robot_1", {{Vec2(8, 8), VictimLabel::kUnknown}, {Vec2(8 + 1.5 * merge, 8), VictimLabel::kUnknown}}, t));
    ASSERT_EQ(tie.dut().records().size(), 2u);
    ASSERT_TRUE(tie.batch("robot_2", {{Vec2(8 + 0.75 * merge, 8), VictimLabel::kReal}}, t)) << merge;
    // Records on cell boundaries and a candidate across them.
    Twins edge(merge);
    const double cell = std::max(merge, 0.25);
    ASSERT_TRUE(edge.batch("robot_1", {{Vec2(cell, cell), VictimLabel::kUnknown}, {Vec2(-cell, 0), VictimLabel::kUnknown}}, t));
    ASSERT_TRUE(edge.batch("robot_2", {{Vec2(cell - merge, cell), VictimLabel::kUnknown}, {Vec2(0, 0), VictimLabel::kUnknown},
                                       {Vec2(std::nextafter(cell, 0.0), std::nextafter(cell, 0.0)), VictimLabel::kUnknown}}, t));
  }
}

TEST(VictimRegistryIndex, FarOutAndNonFiniteInputDecideAsTheLinearScan) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const double max = std::numeric_limits<double>::max();
  Twins twins(0.5);
  const SimTime t = SimTime::from_seconds(1);
  ASSERT_TRUE(twins.batch("robot_1", {{Vec2(1e12, 1e12), VictimLabel::kUnknown}, {Vec2(-1e300, 3), VictimLabel::kReal},
                                      {Vec2(nan, 0), VictimLabel::kReal}, {Vec2(0, inf), VictimLabel::kReal},
                                      {Vec2(max, max), VictimLabel::kUnknown}, {Vec2(2, 2), VictimLabel::kUnknown}}, t));
  // Merging with the far records (and their mean overflowing to infinity: never matched again).
  ASSERT_TRUE(twins.batch("robot_2", {{Vec2(1e12, 1e12 + 0.25), VictimLabel::kNegative}, {Vec2(-1e300, 3.1), VictimLabel::kUnknown},
                                      {Vec2(max, max), VictimLabel::kUnknown}, {Vec2(max, max), VictimLabel::kUnknown},
                                      {Vec2(2.1, 2), VictimLabel::kUnknown}, {Vec2(5e8, 5e8), VictimLabel::kUnknown}}, t));
  ASSERT_TRUE(twins.batch("robot_3", {{Vec2(5e8, 5e8 + 0.1), VictimLabel::kUnknown}, {Vec2(2, 2.2), VictimLabel::kUnknown}}, t));
  // A restored record that is not finite (a journal written by hand): never matched, as before.
  std::vector<VictimRecord> rs;
  for (const auto& [id, r] : twins.dut().records()) rs.push_back(r);
  VictimRecord odd;
  odd.id = 40;
  odd.position = Vec2(nan, 1);
  rs.push_back(odd);
  VictimRegistry dut(0.5);
  test::LinearVictimRegistry ref(0.5);
  dut.restore(rs);
  ref.restore(rs);
  ASSERT_TRUE(same_records(dut, ref));
  const std::vector<Candidate> cs = {{Vec2(nan, 1), VictimLabel::kReal}, {Vec2(2, 2), VictimLabel::kReal}, {Vec2(0.3, 1), VictimLabel::kUnknown}};
  EXPECT_EQ(dut.on_candidates("robot_4", cs, t), ref.on_candidates("robot_4", cs, t));
  EXPECT_TRUE(same_records(dut, ref));
}

// A copy is a registry of its own: its grid points at its own records (a sighting merged into the
// copy moves the copy's record, not the original's).
TEST(VictimRegistryIndex, ACopyMergesIntoItsOwnRecords) {
  VictimRegistry original(0.5);
  original.on_candidates("robot_1", {{Vec2(5, 5), VictimLabel::kUnknown}}, SimTime::from_seconds(1));
  VictimRegistry copy = original;
  copy.on_candidates("robot_2", {{Vec2(5.25, 5), VictimLabel::kReal}}, SimTime::from_seconds(2));
  EXPECT_EQ(copy.find(1)->sightings, 2u);
  EXPECT_EQ(copy.find(1)->label, VictimLabel::kReal);
  EXPECT_EQ(original.find(1)->sightings, 1u);
  EXPECT_EQ(original.find(1)->position.x(), 5.0);
  VictimRegistry assigned(0.5);
  assigned = copy;
  assigned.on_candidates("robot_3", {{Vec2(5.25, 5), VictimLabel::kUnknown}}, SimTime::from_seconds(3));
  EXPECT_EQ(assigned.find(1)->sightings, 3u);
  EXPECT_EQ(copy.find(1)->sightings, 2u);
  EXPECT_EQ(assigned.records().size(), 1u);
}

}  // namespace
}  // namespace usar::bridge
