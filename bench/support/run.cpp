#include "bench/support/run.h"

#include <cstdlib>

namespace usar::bench {

std::filesystem::path build_dir() { return std::filesystem::read_symlink("/proc/self/exe").parent_path().parent_path(); }

int domain_from_env(int fallback) {
  const char* env = std::getenv("USAR_DOMAIN");
  return env ? std::atoi(env) : fallback;
}

}  // namespace usar::bench
