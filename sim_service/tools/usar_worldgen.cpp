// usar_worldgen: generates N worlds per coverage level with the chapter-5
// generator, rates each (local minima and the three 5.3.3 heuristics) and
// selects a trial set the way the thesis did (5.4): the median band of local
// minima counts, then the heuristics. Prints a table of what it chose and why
// and can save the chosen worlds (YAML, and PNG with --png).
//
//   usar_worldgen                       # thesis: 20 worlds at 5, 10, 15, 20 %, choose 5 each
//   usar_worldgen --count 20 --save trials/worlds --png
#include <cstdio>
#include <filesystem>
#include <string>

#include "common/config/yaml_reader.h"
#include "common/core/args.h"
#include "system/profile/profile.h"
#include "sim_service/config/world_yaml.h"
#include "sim_service/core/generator.h"
#include "sim_service/core/trial_selection.h"
#include "sim_service/render/render.h"

namespace usar::sim {
namespace {

const char* kUsage =
    "usage: usar_worldgen [--profile P] [--set key=value]... [--count N] [--choose K] [--band B]\n"
    "                     [--coverage C1,C2,...] [--first-seed S] [--save DIR] [--png]";
const char* kDescription =
    "Generator inputs and difficulty parameters come from the profile (world.generator, world.difficulty).";

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::kChosen: return "chosen";
    case Verdict::kOutsideBand: return "rejected";
    case Verdict::kRejectedByHeuristics: return "rejected";
    case Verdict::kFailed: return "failed";
  }
  return "?";
}

int run(int argc, char** argv) {
  std::string profile = "default", save_dir;
  std::vector<std::string> overrides;
  std::vector<double> coverages{0.05, 0.10, 0.15, 0.20};
  int count = 20, first_seed = -1;
  SelectionConfig sel;
  bool png = false;
  // Whole numbers in a range, read as the numbers they were (2.5 counts as 2).
  auto whole = [](int& target, double lo, double hi) {
    return [&target, lo, hi](const std::string& v) { target = static_cast<int>(cli::to_number_in(v, lo, hi)); };
  };
  cli::ArgParser args(kUsage, kDescription);
  args.option("--profile", "P", "the profile (default: default)", profile)
      .repeated("--set", "key=value", "a profile override", overrides)
      .option("--count", "N", "worlds generated per coverage level (default 20, as the thesis)", whole(count, 1, 100000))
      .option("--choose", "K", "worlds chosen per level (default 5)", whole(sel.choose, 1, 100000))
      .option("--band", "B", "local minima may differ from the median by B (default 2; widened if too few remain)",
              whole(sel.band, 0, 100000))
      .option("--coverage", "LIST", "target obstacle coverages (default 0.05,0.10,0.15,0.20)",
              [&](const std::string& v) {
                coverages.clear();
                for (const auto& c : cli::split_list(v)) coverages.push_back(cli::to_number_in(c, 0.0, 0.5));
              })
      .option("--first-seed", "S", "seeds S .. S+N-1 (default the profile's world.generator.seed)",
              whole(first_seed, 0, 2147483647))
      .option("--save", "DIR", "write the chosen worlds to DIR/<name>.yaml", save_dir)
      .flag("--png", "with --save, also DIR/<name>.png (minima marked)", png);
  if (!args.parse(argc, argv)) return 0;
  const Profile p = load_profile(profile, overrides);
  const std::uint32_t seed0 = first_seed >= 0 ? static_cast<std::uint32_t>(first_seed) : p.world.generator.seed;
  if (!save_dir.empty()) std::filesystem::create_directories(save_dir);
  int failures = 0;
  for (const double coverage : coverages) {
    std::vector<CandidateWorld> candidates;
    for (int k = 0; k < count; ++k) {
      CandidateWorld c;
      GeneratorConfig g = p.world.generator;
      g.seed = seed0 + static_cast<std::uint32_t>(k);
      g.obstacle_coverage = coverage;
      c.seed = g.seed;
      try {
        c.world = generate_world(g);
        c.difficulty = evaluate_difficulty(c.world, p.world.difficulty);
        c.generated = true;
      } catch (const GenerationError& e) {
        c.error = e.what();
      }
      candidates.push_back(std::move(c));
    }
    const Selection s = select_trial_set(candidates, sel);
    std::printf("\ncoverage %.0f %%: %d worlds (seeds %u..%u); local minima median %g, band %d..%d (+/- %d%s)\n",
                100 * coverage, count, seed0, seed0 + static_cast<std::uint32_t>(count) - 1, s.median, s.low, s.high,
                s.band, s.band > sel.band ? ", widened: too few worlds in the configured band" : "");
    std::printf("%6s %5s %9s %8s %6s %7s %7s %6s %10s  %-9s %s\n", "seed", "voids", "obstacles", "coverage", "minima",
                "trapped", "inacc.", "narrow", "clustering", "decision", "why");
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const CandidateWorld& c = candidates[i];
      const Decision& d = s.decisions[i];
      if (!c.generated) {
        ++failures;
        std::printf("%6u %5s %9s %8s %6s %7s %7s %6s %10s  %-9s %s\n", c.seed, "-", "-", "-", "-", "-", "-", "-", "-",
                    verdict_name(d.verdict), d.reason.c_str());
        continue;
      }
      const DifficultyReport& r = c.difficulty;
      std::printf("%6u %5zu %9zu %7.2f%% %6d %6.1f%% %7d %6d %10.2f  %-9s %s\n", c.seed, c.world.voids.size(),
                  c.world.obstacles.size(), 100 * c.world.obstacle_coverage(), r.local_minima, 100 * r.trapped_fraction,
                  r.inaccessible_voids, r.narrow_passages, r.clustering, verdict_name(d.verdict), d.reason.c_str());
    }
    if (!save_dir.empty())
      for (std::size_t i : s.chosen) {
        const CandidateWorld& c = candidates[i];
        const std::string base = (std::filesystem::path(save_dir) / c.world.name).string();
        save_world(c.world, base + ".yaml");
        if (png) {
          Overlay overlay;
          overlay.marks = c.difficulty.minima;
          save_rendering(c.world, overlay, RenderOptions{}, base + ".png");
        }
        std::printf("saved %s.yaml%s\n", base.c_str(), png ? " (+ .png)" : "");
      }
  }
  std::printf("\nlocal minima: basins of the potential field where a point robot heading for the nearest victim is "
              "trapped; inacc.: voids no robot can enter; narrow: passages %g..%g m wide between structures; "
              "clustering: coefficient of variation of coverage over %g m squares (docs/simulation.md)\n",
              p.world.difficulty.narrow_min_m, p.world.difficulty.narrow_max_m, p.world.difficulty.cluster_cell_m);
  return failures > 0 ? 3 : 0;
}

}  // namespace
}  // namespace usar::sim

int main(int argc, char** argv) {
  try {
    return usar::sim::run(argc, argv);
  } catch (const usar::config::ConfigError& e) {
    std::fprintf(stderr, "usar_worldgen: %s", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "usar_worldgen: %s\n", e.what());
    return 1;
  }
}
