// usar_render: draws a world (a world file or a generator seed), optionally
// robot paths and the ground-truth coverage they achieved, to SVG or PNG.
//
//   usar_render --world run/world.yaml --out world.png
//   usar_render --seed 3 --coverage 0.15 --out world.svg --minima
//   usar_render --world w.yaml --paths run/paths.csv --coverage-overlay --out run.png
//
// Paths CSV: one pose per line, "robot_id,x,y[,theta]" (m, rad); '#' starts a comment.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "common/config/yaml_reader.h"
#include "common/core/args.h"
#include "system/profile/profile.h"
#include "sim_service/config/world_yaml.h"
#include "sim_service/core/difficulty.h"
#include "sim_service/core/generator.h"
#include "sim_service/render/render.h"

namespace usar::sim {
namespace {

const char* kUsage =
    "usage: usar_render (--world FILE | --seed N [--coverage C]) [--out FILE.svg|FILE.png]\n"
    "                   [--profile P] [--set key=value]... [--scale PX_PER_M] [--paths FILE.csv]\n"
    "                   [--coverage-overlay] [--minima] [--no-victims]";

std::vector<std::pair<std::string, std::vector<Pose2D>>> read_paths(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read paths file '" + file + "'");
  std::map<std::string, std::size_t> index;
  std::vector<std::pair<std::string, std::vector<Pose2D>>> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::stringstream ss(line);
    std::string id, field;
    std::vector<double> v;
    std::getline(ss, id, ',');
    if (id == "robot_id" || id == "robot") continue;  // a header line
    while (std::getline(ss, field, ',')) {
      char* end = nullptr;
      const double d = std::strtod(field.c_str(), &end);
      if (end == field.c_str() || !std::isfinite(d))
        throw std::runtime_error(file + ":" + std::to_string(n) + ": '" + field + "' is not a number");
      v.push_back(d);
    }
    if (v.size() < 2 || v.size() > 3)
      throw std::runtime_error(file + ":" + std::to_string(n) + ": expected robot_id,x,y[,theta]");
    auto it = index.find(id);
    if (it == index.end()) {
      it = index.emplace(id, out.size()).first;
      out.push_back({id, {}});
    }
    auto& poses = out[it->second].second;
    double theta = v.size() == 3 ? v[2] : 0.0;
    if (v.size() == 2 && !poses.empty()) theta = std::atan2(v[1] - poses.back().y, v[0] - poses.back().x);
    poses.push_back({v[0], v[1], theta});
  }
  return out;
}

int run(int argc, char** argv) {
  std::string world_file, out = "world.png", paths_file, profile = "default";
  std::vector<std::string> overrides;
  long seed = -1;
  double coverage = -1.0, scale = 30.0;
  bool coverage_overlay = false, minima = false, victims = true;
  cli::ArgParser args(kUsage);
  args.option("--world", "FILE", "a world YAML file", world_file)
      .option("--seed", "N", "generate the world (the profile's world.generator, this seed)",
              [&](const std::string& v) { seed = static_cast<long>(cli::to_number_in(v, 0, 2147483647)); })
      .option("--coverage", "C", "target obstacle coverage for --seed (fraction, e.g. 0.15)",
              [&](const std::string& v) { coverage = cli::to_number_in(v, 0.0, 0.5); })
      .option("--out", "FILE", ".svg or .png (default world.png)", out)
      .option("--scale", "PX_PER_M", "pixels per metre (default 30)",
              [&](const std::string& v) { scale = cli::to_number_in(v, 1, 1000); })
      .option("--paths", "FILE.csv", "robot paths: robot_id,x,y[,theta] per line", paths_file)
      .option("--profile", "P", "the profile (default: default)", profile)
      .repeated("--set", "key=value", "a profile override", overrides)
      .flag("--coverage-overlay", "shade what the paths' cameras covered (the trials' coverage metric)",
            coverage_overlay)
      .flag("--minima", "mark the local minima of the difficulty measure", minima)
      .flag("--no-victims", "leave the victims out", [&] { victims = false; });
  if (!args.parse(argc, argv)) return 0;
  if (world_file.empty() == (seed < 0)) throw std::invalid_argument("give exactly one of --world and --seed\n" + std::string(kUsage));
  const Profile p = load_profile(profile, overrides);
  World w;
  if (!world_file.empty()) {
    w = load_world(world_file);
  } else {
    GeneratorConfig g = p.world.generator;
    g.seed = static_cast<std::uint32_t>(seed);
    if (coverage >= 0) g.obstacle_coverage = coverage;
    w = generate_world(g);
  }
  Overlay overlay;
  if (!paths_file.empty()) overlay.paths = read_paths(paths_file);
  CoverageTracker::Params cp;
  cp.range_m = p.sim.camera.identify_range_m;
  cp.fov_rad = deg_to_rad(p.sim.camera.fov_deg);
  CoverageTracker tracker(w, cp);
  if (coverage_overlay) {
    for (const auto& path : overlay.paths)
      for (const Pose2D& pose : path.second) tracker.observe(pose);
    overlay.coverage = &tracker;
  }
  if (minima) overlay.marks = evaluate_difficulty(w, p.world.difficulty).minima;
  RenderOptions o;
  o.pixels_per_m = scale;
  o.victims = victims;
  save_rendering(w, overlay, o, out);
  std::printf("%s: %s (%zu obstacles, %zu voids, coverage %.2f %%)%s\n", out.c_str(), w.name.c_str(),
              w.obstacles.size(), w.voids.size(), 100 * w.obstacle_coverage(),
              coverage_overlay ? (", environment coverage " + std::to_string(100 * tracker.coverage()) + " %").c_str() : "");
  return 0;
}

}  // namespace
}  // namespace usar::sim

int main(int argc, char** argv) {
  try {
    return usar::sim::run(argc, argv);
  } catch (const usar::config::ConfigError& e) {
    std::fprintf(stderr, "usar_render: %s", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "usar_render: %s\n", e.what());
    return 1;
  }
}
