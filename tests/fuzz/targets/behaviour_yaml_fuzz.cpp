// Behaviour-set YAML (robot_controller/config/behaviour_yaml.cpp), the documents of
// BEHAVIOUR_LOAD and BEHAVIOUR_ADD: the parsers never throw or crash; a set they accept is
// written by behaviour_set_to_yaml() to text that parses back to the same set.
#include <cstddef>
#include <cstdint>
#include <string>

#include "robot_controller/config/behaviour_yaml.h"
#include "tests/fuzz/targets/fuzz_input.h"

namespace {

void check_round_trip(const usar::controller::ParsedBehaviours& p) {
  if (!p.ok) return;
  const std::string saved = usar::controller::behaviour_set_to_yaml(p.active, p.behaviours);
  const auto back = usar::controller::parse_behaviour_set(saved, "saved behaviour set");
  usar::fuzz::require(back.ok, "a saved behaviour set does not load", back.error + "\n" + saved);
  const std::string again = usar::controller::behaviour_set_to_yaml(back.active, back.behaviours);
  usar::fuzz::require(again == saved, "save(load(save(b))) differs from save(b)", saved + "\n---\n" + again);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(usar::fuzz::as_text(data, size));
  const auto set = usar::controller::parse_behaviour_set(text, "fuzz BEHAVIOUR_LOAD document");
  usar::fuzz::require(set.ok == set.error.empty(), "ok and error disagree", set.error);
  // A set with no behaviours cannot be saved and loaded as a set; the loader refuses it.
  if (!set.behaviours.empty()) check_round_trip(set);
  const auto one = usar::controller::parse_behaviour(text, "fuzzed", "fuzz BEHAVIOUR_ADD document");
  usar::fuzz::require(one.ok == one.error.empty(), "ok and error disagree", one.error);
  return 0;
}
