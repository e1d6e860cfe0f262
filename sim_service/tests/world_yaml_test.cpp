// World files: YAML save and load give the same world back; bad files are
// refused naming the file, the line and what is allowed.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/config/yaml_reader.h"
#include "sim_service/config/world_yaml.h"
#include "sim_service/core/generator.h"

namespace usar::sim {
namespace {

void expect_same(const World& a, const World& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    EXPECT_EQ(a.obstacles[i].x, b.obstacles[i].x);
    EXPECT_EQ(a.obstacles[i].y, b.obstacles[i].y);
    EXPECT_EQ(a.obstacles[i].width, b.obstacles[i].width);
    EXPECT_EQ(a.obstacles[i].height, b.obstacles[i].height);
    EXPECT_EQ(a.obstacles[i].theta, b.obstacles[i].theta);
  }
  ASSERT_EQ(a.voids.size(), b.voids.size());
  for (std::size_t i = 0; i < a.voids.size(); ++i) {
    EXPECT_EQ(a.voids[i].x, b.voids[i].x);
    EXPECT_EQ(a.voids[i].y, b.voids[i].y);
    EXPECT_EQ(a.voids[i].width, b.voids[i].width);
    EXPECT_EQ(a.voids[i].height, b.voids[i].height);
    ASSERT_EQ(a.voids[i].openings.size(), b.voids[i].openings.size());
    for (std::size_t k = 0; k < a.voids[i].openings.size(); ++k) {
      EXPECT_EQ(a.voids[i].openings[k].a, b.voids[i].openings[k].a);
      EXPECT_EQ(a.voids[i].openings[k].b, b.voids[i].openings[k].b);
    }
  }
  ASSERT_EQ(a.victims.size(), b.victims.size());
  for (std::size_t i = 0; i < a.victims.size(); ++i) {
    EXPECT_EQ(a.victims[i].id, b.victims[i].id);
    EXPECT_EQ(a.victims[i].fiducial_id, b.victims[i].fiducial_id);
    EXPECT_EQ(a.victims[i].position, b.victims[i].position);
    EXPECT_EQ(a.victims[i].real, b.victims[i].real);
  }
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    EXPECT_EQ(a.robots[i].id, b.robots[i].id);
    EXPECT_EQ(a.robots[i].pose.x, b.robots[i].pose.x);
    EXPECT_EQ(a.robots[i].pose.y, b.robots[i].pose.y);
    EXPECT_EQ(a.robots[i].pose.theta, b.robots[i].pose.theta);
  }
}

TEST(WorldYaml, GeneratedWorldsRoundTripExactly) {
  for (const double coverage : {0.05, 0.10, 0.15, 0.20}) {
    GeneratorConfig g;
    g.seed = 11;
    g.obstacle_coverage = coverage;
    const World w = generate_world(g);
    const World back = parse_world(world_to_yaml(w), "round trip");
    expect_same(w, back);
    EXPECT_EQ(world_to_yaml(back), world_to_yaml(w));
  }
}

TEST(WorldYaml, SaveAndLoadAFile) {
  World w = generate_world(GeneratorConfig{});
  w.obstacles.push_back({3.0, 4.0, 1.5, 0.25, 0.3});  // a rotated, non-square obstacle too
  const std::string path = (std::filesystem::temp_directory_path() / "usar_world_yaml_test.yaml").string();
  save_world(w, path);
  expect_same(w, load_world(path));
  std::remove(path.c_str());
  EXPECT_THROW(save_world(w, "/nonexistent-dir/x.yaml"), std::runtime_error);
}

TEST(WorldYaml, StrictAboutKeysAndValues) {
  const std::string good = "name: w\nsize_m: [10, 10]\nrobots:\n  - {id: robot_1, pose: [1, 1, 0]}\n";
  EXPECT_EQ(parse_world(good, "good").robots.size(), 1u);
  try {
    parse_world("name: w\nsize_m: [10, 10]\nobstacels: []\n", "typo.yaml");
    FAIL() << "an unknown key must be refused";
  } catch (const config::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("typo.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("obstacels"), std::string::npos) << what;
  }
  try {
    parse_world("victims:\n  - {id: 1, fiducial: 101, position: [1, 1], kind: purple}\n", "kind.yaml");
    FAIL() << "an unknown victim kind must be refused";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("real, negative"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_world("robots:\n  - {pose: [1, 1, 0]}\n", "noid.yaml"), config::ConfigError);
  EXPECT_THROW(parse_world("size_m: [10]\n", "size.yaml"), config::ConfigError);
  EXPECT_THROW(parse_world("size_m: [10, 10\n", "syntax.yaml"), config::ConfigError);
}

}  // namespace
}  // namespace usar::sim
