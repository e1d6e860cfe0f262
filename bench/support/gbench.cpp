#include "bench/support/gbench.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "bench/support/report.h"
#include "bench/support/stats.h"

namespace usar::bench {

namespace {

/// The display reporter --benchmark_format asks for, and each run's CPU time kept on the way.
class Collector : public benchmark::BenchmarkReporter {
 public:
  explicit Collector(benchmark::BenchmarkReporter* display) : display_(display) {}

  bool ReportContext(const Context& context) override { return display_->ReportContext(context); }
  void ReportRuns(const std::vector<Run>& runs) override {
    display_->ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const std::string name = r.run_name.function_name + (r.run_name.args.empty() ? "" : "/" + r.run_name.args);
      const double ns = r.GetAdjustedCPUTime() * 1e9 / benchmark::GetTimeUnitMultiplier(r.time_unit);
      if (r.run_type == Run::RT_Iteration)
        iterations_[name].push_back(ns);
      else if (r.aggregate_name == "median" && r.aggregate_unit == benchmark::kTime)
        medians_[name] = ns;
    }
  }
  void Finalize() override { display_->Finalize(); }

  /// Median CPU ns per iteration of every benchmark that ran.
  std::map<std::string, double> cpu_ns() const {
    std::map<std::string, double> out = medians_;  // --benchmark_report_aggregates_only reports only these
    for (const auto& [name, v] : iterations_)
      if (!out.count(name)) out[name] = percentile(v, 0.5);
    return out;
  }

 private:
  benchmark::BenchmarkReporter* display_;
  std::map<std::string, std::vector<double>> iterations_;
  std::map<std::string, double> medians_;
};

}  // namespace

int run_benchmarks(int argc, char** argv, const std::string& bench, const std::vector<BaselineRatio>& ratios) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  Collector collector(benchmark::CreateDefaultDisplayReporter());
  benchmark::RunSpecifiedBenchmarks(&collector);
  benchmark::Shutdown();
  const auto ns = collector.cpu_ns();
  nlohmann::json jr = nlohmann::json::object();
  for (const BaselineRatio& r : ratios) {
    const auto v = ns.find(r.value), b = ns.find(r.baseline);
    if (v == ns.end() || b == ns.end()) continue;  // filtered out
    jr[r.key] = ratio(v->second, b->second);
    std::printf("ratio %s / %s (CPU time, same run): %.2fx\n", r.value.c_str(), r.baseline.c_str(),
                jr[r.key].get<double>());
  }
  print_result_line(bench, {{"cpu_ns", ns}, {"ratios", jr}});
  return 0;
}

}  // namespace usar::bench
