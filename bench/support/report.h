#pragma once

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/support/stats.h"

namespace usar::bench {

/// A bench's latency table, printed alike by every bench: rows of n / p50 / p99 / max in one
/// unit, then rows comparing two of them at the p50 and the p99 (a ratio to a same-run
/// baseline, or the difference: what one adds to the other). json() is the same table for the
/// result line.
class ResultTable {
 public:
  /// `quantity`: what the rows measure (the header, e.g. "round trip"); `unit`: "ms", "us", "s".
  ResultTable(std::string quantity, std::string unit);

  /// A measured row; `key` names it in the JSON, `note` (optional) follows it on its line.
  ResultTable& add(const std::string& key, const std::string& label, const Summary& s, const std::string& note = "");
  /// Row `value_key` / row `baseline_key` at p50 and p99 (ratio(); 0 without a baseline).
  ResultTable& add_ratio(const std::string& key, const std::string& label, const std::string& value_key,
                         const std::string& baseline_key);
  /// Row `value_key` - row `baseline_key` at p50 and p99, in the unit.
  ResultTable& add_difference(const std::string& key, const std::string& label, const std::string& value_key,
                              const std::string& baseline_key);

  /// The measured row `key` (throws std::out_of_range if there is none).
  const Summary& row(const std::string& key) const;

  /// The table, indented by two spaces, one line per row.
  void print(std::FILE* out = stdout) const;
  /// {"unit": U, "rows": {key: {n, p50, p99, max}}, "ratios": {key: {p50, p99}}, "differences": {...}}.
  nlohmann::json json() const;

 private:
  struct Row {
    std::string key, label, note;
    Summary s;
  };
  struct Comparison {
    std::string key, label;
    bool is_ratio = true;
    double p50 = 0, p99 = 0;
  };
  const Row& find(const std::string& key) const;
  std::string quantity_, unit_;
  std::vector<Row> rows_;
  std::vector<Comparison> comparisons_;
};

/// Prints "<bench>-result: <j as one line of JSON>", the last line of a bench's output: what
/// the docs quote and the bench-smoke tests parse (bench/support/result_check.cmake).
void print_result_line(const std::string& bench, const nlohmann::json& j, std::FILE* out = stdout);

}  // namespace usar::bench
