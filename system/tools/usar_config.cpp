// usar_config check PROFILE [--set key=value ...]: validates a profile and prints what it runs.
#include <cstdio>
#include <string>
#include <vector>

#include "common/config/yaml_reader.h"
#include "common/core/args.h"
#include "system/profile/profile.h"

int main(int argc, char** argv) {
  std::vector<std::string> words, overrides;
  usar::cli::ArgParser parser("usage: usar_config check PROFILE [--set key=value ...]",
                              "Validates a profile (with its overrides) and prints what it runs.");
  parser.repeated("--set", "key=value", "a profile override", overrides)
      .positionals("check PROFILE", "the command (check) and a name in config/ or a YAML file", words, 2, 2);
  try {
    if (!parser.parse(argc, argv)) return 0;
    if (words[0] != "check") throw usar::cli::UsageError("unknown command '" + words[0] + "' (allowed: check)\n" +
                                                         parser.synopsis());
  } catch (const usar::cli::UsageError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  try {
    const usar::Profile p = usar::load_profile(words[1], overrides);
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
