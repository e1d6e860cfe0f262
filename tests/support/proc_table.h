#pragma once

#include <sys/types.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace usar::testing {

/// One process as /proc shows it.
struct ProcEntry {
  pid_t pid = -1;
  pid_t ppid = -1;
  std::string cmdline;  ///< argv joined by spaces
};

/// Every process readable in /proc now (one that exits while being read is left out).
std::vector<ProcEntry> list_processes();

/// The pids of every process whose command line (argv joined by spaces, with one space after the
/// last argument) contains every one of `parts`. End a part with a space where an argument must
/// end there: "dds.domain=9 " is domain 9, not 90-99.
std::vector<pid_t> find_processes(const std::vector<std::string>& parts);

/// The pid of a process whose command line contains every one of `parts` (as find_processes;
/// the last one listed if several do), or -1.
pid_t find_process(const std::vector<std::string>& parts);

/// The process's resident set size (VmRSS of /proc/<pid>/status) in KiB; nothing once it has exited.
std::optional<std::uint64_t> rss_kib(pid_t pid);

}  // namespace usar::testing
