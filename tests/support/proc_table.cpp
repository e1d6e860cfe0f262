#include "tests/support/proc_table.h"

#include <dirent.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace usar::testing {

namespace {

std::optional<ProcEntry> read_entry(pid_t pid) {
  const std::string dir = "/proc/" + std::to_string(pid);
  std::ifstream c(dir + "/cmdline");
  std::stringstream ss;
  ss << c.rdbuf();
  ProcEntry e;
  e.pid = pid;
  e.cmdline = ss.str();
  while (!e.cmdline.empty() && e.cmdline.back() == '\0') e.cmdline.pop_back();
  for (auto& ch : e.cmdline)
    if (ch == '\0') ch = ' ';
  // /proc/<pid>/stat: "pid (comm) state ppid ...": comm may hold spaces and parentheses.
  std::ifstream s(dir + "/stat");
  std::string stat((std::istreambuf_iterator<char>(s)), std::istreambuf_iterator<char>());
  const auto close = stat.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream rest(stat.substr(close + 1));
  char state = 0;
  rest >> state >> e.ppid;
  if (!rest) return std::nullopt;
  return e;
}

}  // namespace

std::vector<ProcEntry> list_processes() {
  std::vector<ProcEntry> out;
  DIR* d = opendir("/proc");
  if (d == nullptr) return out;
  while (dirent* e = readdir(d)) {
    const pid_t pid = std::atoi(e->d_name);
    if (pid <= 0) continue;
    if (auto entry = read_entry(pid)) out.push_back(std::move(*entry));
  }
  closedir(d);
  return out;
}

pid_t find_process(const std::vector<std::string>& parts) {
  pid_t found = -1;
  for (const auto& e : list_processes()) {
    bool all = true;
    for (const auto& p : parts) all = all && e.cmdline.find(p) != std::string::npos;
    if (all) found = e.pid;
  }
  return found;
}

std::optional<std::uint64_t> rss_kib(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::strtoull(line.c_str() + 6, nullptr, 10);
  return std::nullopt;
}

}  // namespace usar::testing
