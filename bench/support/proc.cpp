#include "bench/support/proc.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

namespace usar::bench {

std::optional<ProcStat> parse_stat(const std::string& text) {
  // "pid (comm) state ppid ...": comm may hold spaces and parentheses, so it ends at the last ')'.
  const auto open = text.find('(');
  const auto close = text.rfind(')');
  if (open == std::string::npos || close == std::string::npos || close < open || close + 2 > text.size())
    return std::nullopt;
  ProcStat s;
  s.comm = text.substr(open + 1, close - open - 1);
  std::istringstream in(text.substr(close + 2));
  std::string field;
  std::uint64_t utime = 0, stime = 0;
  // Fields after the comm, numbered as in proc(5): 3 state, 4 ppid, ..., 14 utime, 15 stime.
  for (int i = 3; i <= 15; ++i) {
    if (!(in >> field)) return std::nullopt;
    if (i == 4) s.ppid = static_cast<pid_t>(std::strtol(field.c_str(), nullptr, 10));
    if (i == 14) utime = std::strtoull(field.c_str(), nullptr, 10);
    if (i == 15) stime = std::strtoull(field.c_str(), nullptr, 10);
  }
  s.cpu_ticks = utime + stime;
  return s;
}

namespace {

/// The value of "Key:   1234 kB" in /proc text, in bytes (0 if absent).
std::uint64_t kib_field(const std::string& text, const std::string& key) {
  const std::string line = key + ":";
  std::size_t pos = 0;
  if (text.compare(0, line.size(), line) != 0) {
    pos = text.find("\n" + line);
    if (pos == std::string::npos) return 0;
    ++pos;
  }
  return std::strtoull(text.c_str() + pos + line.size(), nullptr, 10) * 1024;
}

}  // namespace

ProcMemory parse_status_memory(const std::string& text) { return {kib_field(text, "VmRSS"), kib_field(text, "VmHWM")}; }

std::uint64_t parse_mem_available(const std::string& text) { return kib_field(text, "MemAvailable"); }

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  // A process or thread that exits between open and read makes read() fail with ESRCH, which
  // libstdc++'s filebuf throws past the iterator (it ended 1,000-robot fleet runs): gone = "".
  try {
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  } catch (const std::ios_base::failure&) {
    return {};
  }
}

std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  std::error_code ec;
  // Processes come and go while the folder is read: every step takes an error code, never throws.
  for (auto it = std::filesystem::directory_iterator("/proc", ec); !ec && it != std::filesystem::directory_iterator();
       it.increment(ec)) {
    const auto& e = *it;
    const std::string name = e.path().filename().string();
    if (name.empty() || !std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
    const auto s = parse_stat(read_text(e.path().string() + "/stat"));
    if (s && s->ppid == parent) out.push_back(static_cast<pid_t>(std::atoi(name.c_str())));
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<ThreadCpu> threads_of(pid_t pid) {
  std::vector<ThreadCpu> out;
  std::error_code ec;
  for (auto it = std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task", ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec)) {
    const auto& e = *it;
    const auto s = parse_stat(read_text(e.path().string() + "/stat"));
    if (!s) continue;
    out.push_back({static_cast<pid_t>(std::atoi(e.path().filename().c_str())), s->comm, s->cpu_ticks});
  }
  return out;
}

std::vector<std::string> cmdline_of(pid_t pid) {
  const std::string text = read_text("/proc/" + std::to_string(pid) + "/cmdline");
  std::vector<std::string> out;
  std::string cur;
  for (char c : text) {
    if (c == '\0') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

double cpu_seconds(pid_t pid) {
  const auto s = parse_stat(read_text("/proc/" + std::to_string(pid) + "/stat"));
  return s ? static_cast<double>(s->cpu_ticks) / static_cast<double>(sysconf(_SC_CLK_TCK)) : 0.0;
}

std::uint64_t mem_available() { return parse_mem_available(read_text("/proc/meminfo")); }

std::string load_average() {
  std::istringstream in(read_text("/proc/loadavg"));
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

}  // namespace usar::bench
