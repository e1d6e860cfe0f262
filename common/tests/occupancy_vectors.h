#pragma once

// The occupancy map's test vectors (common/tests/data/occupancy_vectors.json),
// read for the C++ tests that check an implementation of the map rule against
// them (the console's JS copy reads the same file: tests/js/console_units_test.cjs).
// Link nlohmann_json and define USAR_OCCUPANCY_VECTORS as the file's path.

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/core/occupancy_grid.h"

namespace usar::test {

/// One step of a sequence: an update (a source's cells with their values after
/// cycle `tick`), a robot's cycle with its laser hits, or an expectation (every
/// cell above -1 at cycle `tick`, with its value).
struct VectorStep {
  enum class Kind { kUpdate, kHits, kExpect };
  Kind kind = Kind::kUpdate;
  std::string source;
  Tick tick = 0;
  std::vector<std::uint32_t> cells;
  std::vector<std::int8_t> values;
  std::vector<std::uint32_t> hits;
  std::vector<std::pair<std::uint32_t, int>> expected;

  /// The expected value of every cell of a grid of `n` cells (unlisted: -1).
  std::vector<int> expected_values(std::size_t n) const {
    std::vector<int> v(n, OccupancyRule::kMin);
    for (const auto& [cell, value] : expected) v.at(cell) = value;
    return v;
  }
};

struct VectorSequence {
  std::string name;
  std::vector<VectorStep> steps;
};

struct OccupancyVectors {
  OccupancyRule rule;
  GridGeometry geometry;
  std::vector<std::array<std::int64_t, 4>> decay;  ///< value, stamp, now, expected value at now
  std::vector<std::array<int, 2>> shade;           ///< value, shade (0 hidden, 1 grey, 2 black)
  std::vector<std::pair<Vec2, std::int64_t>> index;    ///< world point, its cell (-1 outside)
  std::vector<std::pair<std::uint32_t, Vec2>> centre;  ///< cell, its centre
  std::vector<VectorSequence> streams;  ///< one source, ticks never decreasing
  std::vector<VectorSequence> merges;   ///< several sources, ticks in any order
  std::vector<VectorSequence> hits;     ///< a robot's own grid
};

inline std::vector<VectorSequence> read_sequences(const nlohmann::json& list) {
  std::vector<VectorSequence> out;
  for (const auto& s : list) {
    VectorSequence seq{s.at("name").get<std::string>(), {}};
    for (const auto& j : s.at("steps")) {
      VectorStep st;
      if (j.contains("expect")) {
        st.kind = VectorStep::Kind::kExpect;
        st.tick = j.at("expect").get<Tick>();
        for (const auto& c : j.at("cells")) st.expected.emplace_back(c.at(0).get<std::uint32_t>(), c.at(1).get<int>());
      } else if (j.contains("hits")) {
        st.kind = VectorStep::Kind::kHits;
        st.tick = j.at("cycle").get<Tick>();
        st.hits = j.at("hits").get<std::vector<std::uint32_t>>();
      } else {
        st.tick = j.at("tick").get<Tick>();
        st.source = j.value("source", "");
        st.cells = j.at("cells").get<std::vector<std::uint32_t>>();
        st.values = j.at("values").get<std::vector<std::int8_t>>();
      }
      seq.steps.push_back(std::move(st));
    }
    out.push_back(std::move(seq));
  }
  return out;
}

/// Reads the vectors; throws std::runtime_error if the file is missing or malformed.
inline OccupancyVectors load_occupancy_vectors(const std::string& path = USAR_OCCUPANCY_VECTORS) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the occupancy vectors " + path);
  const nlohmann::json j = nlohmann::json::parse(in);
  OccupancyVectors v;
  const auto& r = j.at("rule");
  if (r.at("min").get<int>() != OccupancyRule::kMin || r.at("max").get<int>() != OccupancyRule::kMax)
    throw std::runtime_error(path + ": the vectors' value range is not OccupancyRule's");
  v.rule.hit_increment = r.at("hit_increment").get<int>();
  v.rule.persist_threshold = r.at("persist_threshold").get<int>();
  const auto& g = j.at("geometry");
  v.geometry.resolution = g.at("resolution").get<double>();
  v.geometry.width = g.at("width").get<int>();
  v.geometry.height = g.at("height").get<int>();
  v.geometry.origin_x = g.at("origin_x").get<double>();
  v.geometry.origin_y = g.at("origin_y").get<double>();
  for (const auto& d : j.at("decay"))
    v.decay.push_back({d.at(0).get<std::int64_t>(), d.at(1).get<std::int64_t>(), d.at(2).get<std::int64_t>(),
                       d.at(3).get<std::int64_t>()});
  for (const auto& s : j.at("shade")) v.shade.push_back({s.at(0).get<int>(), s.at(1).get<int>()});
  for (const auto& p : j.at("index"))
    v.index.emplace_back(Vec2{p.at(0).get<double>(), p.at(1).get<double>()}, p.at(2).get<std::int64_t>());
  for (const auto& c : j.at("centre"))
    v.centre.emplace_back(c.at(0).get<std::uint32_t>(), Vec2{c.at(1).get<double>(), c.at(2).get<double>()});
  v.streams = read_sequences(j.at("streams"));
  v.merges = read_sequences(j.at("merges"));
  v.hits = read_sequences(j.at("hits"));
  return v;
}

}  // namespace usar::test
