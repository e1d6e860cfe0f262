// Profile YAML with `--set` overrides (system/profile/profile.cpp, the path of
// `./usar launch PROFILE --set key=value`). The input is the profile's text, then
// optionally a line "#%set" followed by one override per line. The profile is written to
// a private folder beside links to every config/*.yaml, so `extends: base` (and the rest
// of the chain) loads the real profiles. load_profile() either returns a profile or
// throws ConfigError; nothing else may escape, and a loaded profile can be summarised.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/config/yaml_reader.h"
#include "system/profile/profile.h"
#include "tests/fuzz/targets/fuzz_input.h"

namespace {

namespace fs = std::filesystem;

// The folder the profile is written to: made once per process, removed at exit.
const fs::path& work_dir() {
  static const fs::path dir = [] {
    char tmpl[] = "/tmp/usar_fuzz_profile_XXXXXX";
    if (::mkdtemp(tmpl) == nullptr) std::abort();
    const fs::path d(tmpl);
    for (const auto& e : fs::directory_iterator(fs::path(USAR_SOURCE_DIR) / "config"))
      if (e.path().extension() == ".yaml") fs::create_symlink(e.path(), d / e.path().filename());
    ::unsetenv("USAR_DOMAIN");
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(work_dir(), ec);
    });
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parts = usar::fuzz::split(usar::fuzz::as_text(data, size), "\n#%set\n");
  std::vector<std::string> overrides;
  for (std::size_t i = 1; i < parts.size(); ++i)
    for (const auto line : usar::fuzz::split(parts[i], "\n"))
      if (!line.empty()) overrides.emplace_back(line);
  const fs::path file = work_dir() / "fuzz_profile.yaml";
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << parts[0];
  }
  try {
    const usar::Profile p = usar::load_profile(file.string(), overrides);
    (void)usar::summary(p);
    (void)p.time_scale();
  } catch (const usar::config::ConfigError&) {
    return 0;  // refused with a message naming file, key and value
  }
  return 0;
}
