// Architecture rules that keep the system honest and testable:
// - core libraries (*/core/, common/lockstep/) include neither Fast DDS, generated IDL types nor yaml-cpp;
// - dependencies point one way: common/ includes nothing of the services or the
//   system level above them, and a service includes no other service's node/;
// - ground truth (rt/usar/truth/*) is read only by metrics and tests: no code of
//   the controllers, the intervention service or the operator's side touches it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "tests/support/process.h"

namespace usar {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::vector<fs::path> sources_under(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const auto ext = e.path().extension();
    if (ext == ".h" || ext == ".cpp" || ext == ".hpp" || ext == ".cc") out.push_back(e.path());
  }
  return out;
}

TEST(Architecture, CoreLibrariesIncludeNoMiddlewareAndNoYaml) {
  const fs::path root = testing::source_dir();
  const std::regex forbidden(R"re(#\s*include\s*[<"](fastdds/|fastrtps/|fastcdr/|yaml-cpp/|usar_idl/))re");
  int files = 0;
  for (const char* svc :
       {"common", "sim_service", "robot_controller", "intervention", "hmi_bridge", "trials", "recorder", "bench/fleet"}) {
    for (const auto& p : sources_under(root / svc / "core")) {
      ++files;
      EXPECT_FALSE(std::regex_search(read(p), forbidden)) << p << " is in a core library but includes middleware or YAML";
    }
  }
  // The benches' support library (bench_support, a core: percentiles, the guard, the result line).
  for (const auto& p : sources_under(root / "bench" / "support")) {
    ++files;
    EXPECT_FALSE(std::regex_search(read(p), forbidden)) << p << " is in bench/support but includes middleware or YAML";
  }
  // The lockstep protocol's core (usar_lockstep_core); its DDS plumbing is common/lockstep/node/.
  int lockstep_files = 0;
  for (const auto& p : sources_under(root / "common" / "lockstep")) {
    if (p.string().find("/node/") != std::string::npos || p.string().find("/tests/") != std::string::npos) continue;
    ++lockstep_files;
    EXPECT_FALSE(std::regex_search(read(p), forbidden)) << p << " is in the lockstep core but includes middleware or YAML";
  }
  EXPECT_GT(lockstep_files, 5);
  EXPECT_GT(files, 20);
}

TEST(Architecture, CommonIncludesNothingAboveIt) {
  const fs::path root = testing::source_dir();
  const std::regex upward(
      R"re(#\s*include\s*"(sim_service|robot_controller|intervention|hmi_bridge|trials|launcher|system|tests)/)re");
  int files = 0;
  for (const auto& p : sources_under(root / "common")) {
    if (p.string().find("/tests/") != std::string::npos) continue;  // common's own tests may use the test support
    ++files;
    EXPECT_FALSE(std::regex_search(read(p), upward)) << p << " is in common/ but includes a service or the system level";
  }
  EXPECT_GT(files, 20);
}

TEST(Architecture, NoServiceIncludesAnotherServicesNode) {
  // A service's node/ is its DDS adapter; another program that needs a conversion takes it
  // from common/dds (one conversion per message) instead of linking that whole node.
  const fs::path root = testing::source_dir();
  const char* services[] = {"sim_service", "robot_controller", "intervention", "hmi_bridge", "trials", "launcher"};
  for (const char* from : services) {
    for (const char* to : services) {
      if (std::string(from) == to) continue;
      const std::regex other_node("#\\s*include\\s*\"" + std::string(to) + "/node/");
      for (const auto& p : sources_under(root / from))
        EXPECT_FALSE(std::regex_search(read(p), other_node)) << p << " includes " << to << "/node/";
    }
  }
}

TEST(Architecture, OnlyMetricsAndTestsReadGroundTruth) {
  const fs::path root = testing::source_dir();
  const std::regex truth(R"(kTruthWorld|kTruthRobots|rt/usar/truth|GroundTruthRobot_|WorldDescription_)");
  // The simulation publishes ground truth; nothing on the robots' or the operator's side may use it.
  for (const char* dir : {"robot_controller", "intervention", "hmi_bridge", "launcher"}) {
    for (const auto& p : sources_under(root / dir))
      EXPECT_FALSE(std::regex_search(read(p), truth)) << p << " refers to ground truth";
  }
  for (const char* svc : {"common", "sim_service"})
    for (const auto& p : sources_under(root / svc / "core"))
      EXPECT_FALSE(std::regex_search(read(p), truth)) << p << " refers to the ground-truth topics";
}

}  // namespace
}  // namespace usar
