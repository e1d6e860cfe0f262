// Architecture rules that keep the system honest and testable:
// - core libraries (*/core/, common/lockstep/) include neither Fast DDS, generated IDL types nor yaml-cpp;
// - dependencies point one way: common/ includes nothing of the services or the
//   system level above them, and a service includes no other service's node/;
// - ground truth (rt/usar/truth/*) is read only by metrics and tests: no code of
//   the controllers, the intervention service or the operator's side touches it.
// - a node file (any node/ folder's sources) stays thin: at most 400 lines; decisions go to a
//   core, a protocol shared by processes to its one module (common/lockstep/).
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

std::size_t line_count(const std::string& text) {
  std::size_t n = 0;
  for (const char c : text) n += c == '\n' ? 1 : 0;
  return n + (!text.empty() && text.back() != '\n' ? 1 : 0);
}

TEST(Architecture, NodeFilesStayThin) {
  constexpr std::size_t kMaxNodeLines = 400;
  EXPECT_EQ(line_count("a\nb\n"), 2u);  // the count the limit is in: lines, as `wc -l` (or one unterminated)
  EXPECT_EQ(line_count("a\nb"), 2u);
  const fs::path root = testing::source_dir();
  int files = 0;
  bool saw_sim_node = false;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const fs::directory_entry& e = *it;
    const std::string p = e.path().lexically_relative(root).generic_string();
    const std::string name = e.path().filename().string();
    if (e.is_directory() && (name == "node_modules" || name.rfind('.', 0) == 0 || (it.depth() == 0 && name.rfind("build", 0) == 0))) {
      it.disable_recursion_pending();  // not sources: build trees, npm packages, .git
      continue;
    }
    if (p.find("/node/") == std::string::npos || p.find("/tests/") != std::string::npos) continue;
    const auto ext = e.path().extension();
    if (ext != ".h" && ext != ".cpp") continue;
    ++files;
    saw_sim_node = saw_sim_node || p == "sim_service/node/sim_node.cpp";
    EXPECT_LE(line_count(read(e.path())), kMaxNodeLines)
        << p << " is a node file over " << kMaxNodeLines << " lines: move its decisions into a core, a shared "
        << "protocol into its module (common/lockstep/), not by squeezing lines";
  }
  EXPECT_TRUE(saw_sim_node) << "the scan did not reach the node folders";
  EXPECT_GT(files, 30);
}

}  // namespace
}  // namespace usar
