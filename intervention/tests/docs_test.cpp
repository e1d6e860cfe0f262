// docs/intervention.md documents every recogniser type and parameter the
// registry has; docs/configuration.md every key of the intervention section.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "intervention/core/recogniser_types.h"
#include "tests/support/process.h"

namespace usar::intervention {
namespace {

std::string read(const std::string& rel) {
  std::ifstream f(usar::testing::source_dir() + "/" + rel);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(Docs, EveryRecogniserTypeAndParameterIsDocumented) {
  const std::string doc = read("docs/intervention.md");
  ASSERT_FALSE(doc.empty());
  for (const auto& t : recogniser_types()) {
    const auto at = doc.find("### `" + t.type + "`");
    ASSERT_NE(at, std::string::npos) << "docs/intervention.md has no section for recogniser type " << t.type;
    const auto next = doc.find("\n### ", at + 4);
    const std::string section = doc.substr(at, next == std::string::npos ? std::string::npos : next - at);
    for (const auto& p : t.params)
      EXPECT_NE(section.find("| `" + p.name + "` |"), std::string::npos)
          << t.type << "." << p.name << " is not in its section's parameter table";
  }
}

TEST(Docs, EveryInterventionKeyIsInTheConfigurationReference) {
  const std::string doc = read("docs/configuration.md");
  for (const char* key : {"memory_cycles", "recognisers.<name>", "journal_path", "journal_sync", "resolved_history",
                          "journal_compact_kib", "recognisers.<name>.hold_off_s"})
    EXPECT_NE(doc.find(std::string("| `") + key), std::string::npos) << key;
}

}  // namespace
}  // namespace usar::intervention
