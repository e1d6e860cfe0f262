#include "trials/core/study.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <numeric>

#include "trials/core/sample_stats.h"

namespace usar::trials {

const char* name(ControlSystem s) {
  switch (s) {
    case ControlSystem::kAutonomous: return "autonomous";
    case ControlSystem::kTeleoperated: return "teleoperated";
    case ControlSystem::kBlending: return "blending";
  }
  return "?";
}

const char* name(Metric m) {
  switch (m) {
    case Metric::kCoverage: return "coverage";
    case Metric::kVictims: return "victims_correct";
    case Metric::kInteractions: return "interactions";
    case Metric::kThesisInteractions: return "thesis_interactions";
    case Metric::kTimeImmobile: return "time_immobile_s";
  }
  return "?";
}

const char* title(Metric m) {
  switch (m) {
    case Metric::kCoverage: return "Environment coverage (%)";
    case Metric::kVictims: return "Victims correctly identified";
    case Metric::kInteractions: return "Operator interactions (all kinds)";
    case Metric::kThesisInteractions: return "Operator interactions (waypoints, gain changes, resets)";
    case Metric::kTimeImmobile: return "Time immobile (s, summed over robots)";
  }
  return "?";
}

const std::vector<Metric>& all_metrics() {
  static const std::vector<Metric> kAll = {Metric::kCoverage, Metric::kVictims, Metric::kThesisInteractions,
                                           Metric::kInteractions, Metric::kTimeImmobile};
  return kAll;
}

double value(const TrialSample& s, Metric m) {
  switch (m) {
    case Metric::kCoverage: return 100.0 * s.coverage;
    case Metric::kVictims: return s.victims_correct;
    case Metric::kInteractions: return static_cast<double>(s.interactions);
    case Metric::kThesisInteractions: return static_cast<double>(s.thesis_interactions());
    case Metric::kTimeImmobile: return s.time_immobile_s;
  }
  return 0.0;
}

std::string world_file_name(const std::string& world, int robots) {
  return world + "_r" + std::to_string(robots) + ".yaml";
}

std::vector<TrialSpec> plan_trials(const StudyConfig& s, const std::map<double, std::vector<std::string>>& worlds,
                                   const std::string& world_dir) {
  std::vector<TrialSpec> out;
  for (double level : s.coverage_levels) {
    auto it = worlds.find(level);
    if (it == worlds.end()) continue;
    for (std::size_t w = 0; w < it->second.size(); ++w)
      for (int robots : s.robots)
        for (std::uint32_t seed : s.run_seeds)
          for (double noise : s.laser_noise_sd_m)
            for (ControlSystem sys : s.control_systems) {
              TrialSpec t;
              t.level = level;
              t.world = it->second[w];
              t.world_file = (std::filesystem::path(world_dir) / world_file_name(t.world, robots)).string();
              t.system = sys;
              t.robots = robots;
              t.seed = seed;
              t.laser_noise_sd_m = noise;
              char id[160];
              std::snprintf(id, sizeof id, "c%02d_w%zu_%s_r%d_s%u_n%g", static_cast<int>(std::lround(level * 100)),
                            w + 1, name(sys), robots, seed, noise * 1000);
              t.id = id;
              out.push_back(std::move(t));
            }
  }
  return out;
}

std::vector<std::size_t> execution_order(const std::vector<TrialSpec>& plan) {
  std::vector<std::size_t> order(plan.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (plan[a].robots != plan[b].robots) return plan[a].robots > plan[b].robots;
    return plan[a].level > plan[b].level;
  });
  return order;
}

double value_at(const TrialResult& r, Metric m, double t) {
  double v = 0.0;
  for (const auto& s : r.samples) {
    if (s.time_s > t + 1e-6) break;
    v = value(s, m);
  }
  return v;
}

Series aggregate(const std::vector<const TrialResult*>& trials, Metric m, double duration_s, double period_s) {
  Series out;
  for (double t = 0.0; t <= duration_s + 1e-6; t += period_s) {
    std::vector<double> xs;
    for (const TrialResult* r : trials)
      if (r != nullptr && !r->failed && !r->samples.empty()) xs.push_back(value_at(*r, m, t));
    const MeanSd ms = mean_sd(xs);
    out.time_s.push_back(t);
    out.mean.push_back(ms.mean);
    out.sd.push_back(ms.sd);
    out.n.push_back(static_cast<int>(xs.size()));
  }
  return out;
}

}  // namespace usar::trials
