// docs/topics.md and the code agree: every topic in the table (which is the
// only way code can create a topic) is documented with its type, QoS role and
// lockstep needs, every documented topic exists, and no code spells a topic name itself.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "common/dds/topics.h"
#include "tests/support/process.h"

namespace usar {
namespace {

namespace fs = std::filesystem;

struct DocRow {
  std::string type;
  std::string role;
  std::string lockstep;
};

std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Rows of the form: | `rt/...` | `type` | role | lockstep | ...
std::map<std::string, DocRow> documented_topics() {
  std::map<std::string, DocRow> rows;
  std::istringstream in(read(fs::path(testing::source_dir()) / "docs" / "topics.md"));
  const std::regex row(R"(^\|\s*`(rt/[^`]+)`\s*\|\s*`([^`]+)`\s*\|\s*([a-z_]+)\s*\|\s*([^|]*[^|\s])\s*\|)");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, row)) rows[m[1]] = {m[2], m[3], m[4]};
  }
  return rows;
}

TEST(TopicsDoc, EveryTopicInTheCodeIsDocumentedWithItsTypeAndRole) {
  const auto docs = documented_topics();
  ASSERT_FALSE(docs.empty()) << "no topic rows found in docs/topics.md";
  for (const auto& t : dds::kTopics) {
    const auto it = docs.find(std::string(t.name));
    ASSERT_NE(it, docs.end()) << t.name << " is not documented in docs/topics.md";
    EXPECT_EQ(it->second.type, t.type) << t.name;
    EXPECT_EQ(it->second.role, role_name(t.role)) << t.name;
    EXPECT_EQ(it->second.lockstep, dds::describe(t.lockstep)) << t.name << ": its lockstep column";
  }
}

TEST(TopicsDoc, EveryDocumentedTopicExists) {
  for (const auto& [name, row] : documented_topics()) {
    bool found = false;
    for (const auto& t : dds::kTopics) found = found || t.name == name;
    EXPECT_TRUE(found) << name << " is documented but not in common/dds/topics.h";
  }
}

TEST(TopicsDoc, NoCodeSpellsATopicNameOutsideTheTable) {
  const fs::path root = testing::source_dir();
  const std::regex literal(R"re("rt/[a-z_{}/]+")re");
  for (const char* dir : {"common", "sim_service", "robot_controller", "intervention", "hmi_bridge", "launcher"}) {
    for (const auto& e : fs::recursive_directory_iterator(root / dir)) {
      const auto ext = e.path().extension();
      if (ext != ".h" && ext != ".cpp" && ext != ".hpp") continue;
      if (e.path().filename() == "topics.h") continue;
      if (e.path().string().find("/tests/") != std::string::npos) continue;
      const std::string text = read(e.path());
      EXPECT_FALSE(std::regex_search(text, literal))
          << e.path() << " spells a topic name; use the constants in common/dds/topics.h";
    }
  }
}

}  // namespace
}  // namespace usar
