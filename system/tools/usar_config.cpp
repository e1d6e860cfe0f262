// usar_config check PROFILE [--set key=value ...]: validates a profile and prints what it runs.
#include <cstdio>
#include <string>
#include <vector>

#include "common/config/yaml_reader.h"
#include "system/profile/profile.h"

int main(int argc, char** argv) {
  const char* usage = "usage: usar_config check PROFILE [--set key=value ...]";
  if (argc < 3 || std::string(argv[1]) != "check") {
    std::fprintf(stderr, "%s\n", usage);
    return 2;
  }
  std::vector<std::string> overrides;
  for (int i = 3; i < argc; ++i) {
    if (std::string(argv[i]) == "--set" && i + 1 < argc) {
      overrides.push_back(argv[++i]);
    } else {
      std::fprintf(stderr, "unknown argument '%s'\n%s\n", argv[i], usage);
      return 2;
    }
  }
  try {
    const usar::Profile p = usar::load_profile(argv[2], overrides);
    std::printf("OK: %s\n", usar::summary(p).c_str());
    std::printf("files:");
    for (const auto& f : p.files) std::printf(" %s", f.c_str());
    std::printf("\n");
    return 0;
  } catch (const usar::config::ConfigError& e) {
    std::fprintf(stderr, "%s", e.what());
    return 1;
  }
}
