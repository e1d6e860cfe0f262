#include "bench/support/run.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "common/core/rtps_ports.h"

namespace usar::bench {

std::filesystem::path build_dir() { return std::filesystem::read_symlink("/proc/self/exe").parent_path().parent_path(); }

int domain_from_env(int fallback) {
  const char* env = std::getenv("USAR_DOMAIN");
  if (env == nullptr || *env == '\0') return fallback;
  if (const auto d = rtps::parse_domain(env)) return *d;
  throw std::runtime_error(std::string("USAR_DOMAIN: '") + env + "' is not a DDS domain (allowed: 0 .. " +
                           std::to_string(rtps::kMaxDomain) + ")");
}

std::filesystem::path fresh_run_dir(const std::string& prefix) {
  const char* tmp = std::getenv("TMPDIR");
  std::string templ = std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/" + prefix + "-XXXXXX";
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  if (mkdtemp(buf.data()) == nullptr)
    throw std::runtime_error("cannot make a run folder " + templ + ": " + std::strerror(errno));
  return std::filesystem::path(buf.data());
}

}  // namespace usar::bench
