#include "tests/support/proc_table.h"

#include <cstdlib>
#include <filesystem>

#include "bench/support/proc.h"

namespace usar::testing {

namespace {

std::optional<ProcEntry> read_entry(pid_t pid) {
  // The /proc parsing is bench/support's (one reader of stat, cmdline and status).
  const auto stat = bench::parse_stat(bench::read_text("/proc/" + std::to_string(pid) + "/stat"));
  if (!stat) return std::nullopt;
  ProcEntry e;
  e.pid = pid;
  e.ppid = stat->ppid;
  for (const auto& arg : bench::cmdline_of(pid)) e.cmdline += (e.cmdline.empty() ? "" : " ") + arg;
  return e;
}

}  // namespace

std::vector<ProcEntry> list_processes() {
  std::vector<ProcEntry> out;
  std::error_code ec;
  for (auto it = std::filesystem::directory_iterator("/proc", ec); !ec && it != std::filesystem::directory_iterator();
       it.increment(ec)) {
    const pid_t pid = std::atoi(it->path().filename().c_str());
    if (pid <= 0) continue;
    if (auto entry = read_entry(pid)) out.push_back(std::move(*entry));
  }
  return out;
}

std::vector<pid_t> find_processes(const std::vector<std::string>& parts) {
  std::vector<pid_t> out;
  for (const auto& e : list_processes()) {
    if (e.cmdline.empty()) continue;  // a kernel thread, or a process that exited while read
    const std::string line = e.cmdline + " ";
    bool all = true;
    for (const auto& p : parts) all = all && line.find(p) != std::string::npos;
    if (all) out.push_back(e.pid);
  }
  return out;
}

pid_t find_process(const std::vector<std::string>& parts) {
  const auto found = find_processes(parts);
  return found.empty() ? -1 : found.back();
}

std::optional<std::uint64_t> rss_kib(pid_t pid) {
  const std::string status = bench::read_text("/proc/" + std::to_string(pid) + "/status");
  if (status.find("\nVmRSS:") == std::string::npos) return std::nullopt;  // gone, or a kernel thread
  return bench::parse_status_memory(status).rss / 1024;
}

}  // namespace usar::testing
