// World YAML (sim_service/config/world_yaml.cpp): parse_world() never crashes; a world it
// accepts is saved by world_to_yaml() to text that parses back to the same world.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/config/yaml_reader.h"
#include "sim_service/config/world_yaml.h"
#include "tests/fuzz/targets/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(usar::fuzz::as_text(data, size));
  usar::sim::World world;
  try {
    world = usar::sim::parse_world(text, "fuzz input");
  } catch (const usar::config::ConfigError&) {
    return 0;  // refused with a message: the expected outcome for most inputs
  }
  const std::string saved = usar::sim::world_to_yaml(world);
  std::string again;
  try {
    again = usar::sim::world_to_yaml(usar::sim::parse_world(saved, "saved world"));
  } catch (const usar::config::ConfigError& e) {
    usar::fuzz::require(false, "a saved world does not load", std::string(e.what()) + "\n" + saved);
  }
  usar::fuzz::require(again == saved, "save(load(save(w))) differs from save(w)", saved + "\n---\n" + again);
  return 0;
}
