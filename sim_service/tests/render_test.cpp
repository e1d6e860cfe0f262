// The renderer (SVG and PNG) and the two tools built on the sim core:
// usar_render and usar_worldgen, run as real processes.
#include <gtest/gtest.h>
#include <png.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "sim_service/config/world_yaml.h"
#include "sim_service/core/generator.h"
#include "sim_service/render/render.h"
#include "tests/support/process.h"

namespace usar::sim {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(testing::build_dir()) / "tests" / "render_test";
  fs::create_directories(dir);
  return dir / name;
}

TEST(Render, SvgDrawsEveryEntity) {
  const World w = generate_world(GeneratorConfig{});
  const std::string svg = render_svg(w);
  EXPECT_EQ(count(svg, "class=\"obstacle\""), w.obstacles.size());
  EXPECT_EQ(count(svg, "class=\"wall\""), 4u);
  EXPECT_EQ(count(svg, "class=\"void\""), w.voids.size());
  std::size_t openings = 0;
  for (const Void& v : w.voids) openings += v.openings.size();
  EXPECT_EQ(count(svg, "class=\"opening\""), openings);
  EXPECT_EQ(count(svg, "class=\"victim real\""), 10u);
  EXPECT_EQ(count(svg, "class=\"victim negative\""), 5u);
  EXPECT_EQ(count(svg, "class=\"robot\""), 3u);
  Overlay o;
  o.paths.push_back({"robot_1", {w.robots[0].pose, Pose2D{10, 10, 0}}});
  RenderOptions no_victims;
  no_victims.victims = false;
  const std::string with_path = render_svg(w, o, no_victims);
  EXPECT_EQ(count(with_path, "class=\"path\" data-robot=\"robot_1\""), 1u);
  EXPECT_EQ(count(with_path, "class=\"victim"), 0u);
}

TEST(Render, ImageShowsObstaclesVictimsAndCoverageWhereTheyAre) {
  World w;
  w.width = w.height = 10.0;
  w.obstacles.push_back({2.0, 2.0, 0.5, 0.5, 0.0});
  w.victims.push_back({1, 101, {8.0, 8.0}, true});
  w.victims.push_back({2, 102, {8.0, 2.0}, false});
  RenderOptions o;
  o.pixels_per_m = 20;
  CoverageTracker tracker(w, CoverageTracker::Params{});
  tracker.observe({5.0, 5.0, kPi / 2});  // looks north: covers (5, 7) but not (5, 3)
  Overlay overlay;
  overlay.coverage = &tracker;
  Image img = render_image(w, overlay, o);
  EXPECT_EQ(img.width, 208);  // (10 m + 2 x 0.2 m wall) x 20 px/m
  EXPECT_EQ(img.height, 208);
  auto pixel = [&](double x, double y) {
    const int px = static_cast<int>((x + 0.2) * 20), py = static_cast<int>((10.0 + 0.2 - y) * 20);
    const std::uint8_t* p = img.at(px, py);
    return std::array<int, 3>{p[0], p[1], p[2]};
  };
  EXPECT_EQ(pixel(2.0, 2.0), (std::array<int, 3>{90, 90, 96})) << "obstacle";
  EXPECT_EQ(pixel(8.0, 8.0), (std::array<int, 3>{30, 170, 60})) << "real victim, green";
  EXPECT_EQ(pixel(8.0, 2.0), (std::array<int, 3>{40, 90, 220})) << "negative victim, blue";
  EXPECT_EQ(pixel(5.0, 7.0), (std::array<int, 3>{255, 236, 170})) << "covered";
  EXPECT_EQ(pixel(5.0, 3.0), (std::array<int, 3>{255, 255, 255})) << "not covered";
  EXPECT_EQ(pixel(-0.1, 5.0), (std::array<int, 3>{20, 20, 20})) << "wall";

  const std::string path = scratch("image.png").string();
  write_png(img, path);
  png_image back{};
  back.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&back, path.c_str())) << back.message;
  EXPECT_EQ(back.width, 208u);
  EXPECT_EQ(back.height, 208u);
  png_image_free(&back);
  EXPECT_THROW(write_png(img, "/nonexistent-dir/x.png"), std::runtime_error);
  EXPECT_THROW(save_rendering(w, overlay, o, scratch("image.gif").string()), std::runtime_error);
}

TEST(Tools, UsarRenderDrawsAGeneratedWorldAndAWorldFileWithPaths) {
  const fs::path out = scratch("seed.svg");
  testing::Process gen("usar_render_seed", "usar_render", {"--seed", "3", "--coverage", "0.15", "--out", out.string(), "--minima"});
  ASSERT_EQ(gen.wait(60s), 0) << gen.output();
  std::ifstream f(out);
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_NE(ss.str().find("generated_s3_c15"), std::string::npos);
  EXPECT_GT(count(ss.str(), "class=\"mark\""), 0u) << "local minima marked";

  GeneratorConfig g;
  g.seed = 3;
  const World w = generate_world(g);
  const fs::path world = scratch("world.yaml"), paths = scratch("paths.csv"), png = scratch("world.png");
  save_world(w, world.string());
  std::ofstream p(paths);
  p << "robot_id,x,y,theta\n";
  for (int k = 0; k < 20; ++k) p << "robot_1," << w.robots[0].pose.x << "," << w.robots[0].pose.y << "," << 0.3 * k << "\n";
  p.close();
  testing::Process file("usar_render_file", "usar_render",
                        {"--world", world.string(), "--paths", paths.string(), "--coverage-overlay", "--out", png.string()});
  ASSERT_EQ(file.wait(60s), 0) << file.output();
  EXPECT_TRUE(fs::exists(png));
  EXPECT_NE(file.output().find("environment coverage"), std::string::npos) << file.output();

  testing::Process bad("usar_render_bad", "usar_render", {"--world", (scratch("missing.yaml")).string()});
  EXPECT_NE(bad.wait(60s), 0);
}

TEST(Tools, UsarWorldgenChoosesAndSavesATrialSet) {
  const fs::path dir = scratch("trial_set");
  fs::remove_all(dir);
  testing::Process gen("usar_worldgen", "usar_worldgen",
                       {"--count", "6", "--choose", "2", "--coverage", "0.10,0.20", "--save", dir.string(), "--png"});
  ASSERT_EQ(gen.wait(120s), 0) << gen.output();
  const std::string out = gen.output();
  EXPECT_EQ(count(out, "chosen #1"), 2u) << out;
  EXPECT_EQ(count(out, "chosen #2"), 2u) << out;
  EXPECT_EQ(count(out, "chosen #3"), 0u) << out;
  std::size_t yaml = 0, png = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".yaml") {
      ++yaml;
      EXPECT_FALSE(load_world(e.path().string()).obstacles.empty());
    }
    png += e.path().extension() == ".png" ? 1 : 0;
  }
  EXPECT_EQ(yaml, 4u);
  EXPECT_EQ(png, 4u);
}

}  // namespace
}  // namespace usar::sim
