#include "bench/support/report.h"

#include <stdexcept>
#include <utility>

namespace usar::bench {

namespace {
constexpr int kLabelWidth = 52;
}  // namespace

ResultTable::ResultTable(std::string quantity, std::string unit) : quantity_(std::move(quantity)), unit_(std::move(unit)) {}

ResultTable& ResultTable::add(const std::string& key, const std::string& label, const Summary& s, const std::string& note) {
  rows_.push_back({key, label, note, s});
  return *this;
}

const ResultTable::Row& ResultTable::find(const std::string& key) const {
  for (const Row& r : rows_)
    if (r.key == key) return r;
  throw std::out_of_range("result table: no row '" + key + "'");
}

const Summary& ResultTable::row(const std::string& key) const { return find(key).s; }

ResultTable& ResultTable::add_ratio(const std::string& key, const std::string& label, const std::string& value_key,
                                    const std::string& baseline_key) {
  const Summary &v = row(value_key), &b = row(baseline_key);
  comparisons_.push_back({key, label, true, ratio(v.p50, b.p50), ratio(v.p99, b.p99)});
  return *this;
}

ResultTable& ResultTable::add_difference(const std::string& key, const std::string& label, const std::string& value_key,
                                         const std::string& baseline_key) {
  const Summary &v = row(value_key), &b = row(baseline_key);
  comparisons_.push_back({key, label, false, v.p50 - b.p50, v.p99 - b.p99});
  return *this;
}

void ResultTable::print(std::FILE* out) const {
  const std::string head = quantity_ + " (" + unit_ + ")";
  std::fprintf(out, "  %-*s %8s %10s %10s %10s\n", kLabelWidth, head.c_str(), "n", "p50", "p99", "max");
  for (const Row& r : rows_)
    std::fprintf(out, "  %-*s %8zu %10.3f %10.3f %10.3f%s%s\n", kLabelWidth, r.label.c_str(), r.s.n, r.s.p50, r.s.p99,
                 r.s.max, r.note.empty() ? "" : "   ", r.note.c_str());
  for (const Comparison& c : comparisons_) {
    if (c.is_ratio)
      std::fprintf(out, "  %-*s %8s %9.2fx %9.2fx\n", kLabelWidth, c.label.c_str(), "", c.p50, c.p99);
    else
      std::fprintf(out, "  %-*s %8s %10.3f %10.3f\n", kLabelWidth, c.label.c_str(), "", c.p50, c.p99);
  }
}

nlohmann::json ResultTable::json() const {
  nlohmann::json j{{"unit", unit_}, {"rows", nlohmann::json::object()}};
  for (const Row& r : rows_) j["rows"][r.key] = {{"n", r.s.n}, {"p50", r.s.p50}, {"p99", r.s.p99}, {"max", r.s.max}};
  for (const Comparison& c : comparisons_) j[c.is_ratio ? "ratios" : "differences"][c.key] = {{"p50", c.p50}, {"p99", c.p99}};
  return j;
}

void print_result_line(const std::string& bench, const nlohmann::json& j, std::FILE* out) {
  std::fprintf(out, "%s-result: %s\n", bench.c_str(), j.dump().c_str());
  std::fflush(out);
}

}  // namespace usar::bench
