#pragma once

#include <sys/types.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

/// What the benches read from /proc: CPU time, resident memory, MemAvailable, the processes and
/// threads they watch. Parsers take the file's text (tested on known text); readers read /proc now.
namespace usar::bench {

/// The fields of /proc/PID/stat (or /proc/PID/task/TID/stat) the bench uses.
struct ProcStat {
  std::string comm;         ///< the name in parentheses (a thread's name for a task)
  pid_t ppid = 0;
  std::uint64_t cpu_ticks = 0;  ///< utime + stime, in clock ticks (sysconf(_SC_CLK_TCK))
};

/// Parses the text of a stat file; nullopt if it is not one.
std::optional<ProcStat> parse_stat(const std::string& text);

/// Resident memory from the text of /proc/PID/status, in bytes: VmRSS (now) and VmHWM (peak).
struct ProcMemory {
  std::uint64_t rss = 0;
  std::uint64_t hwm = 0;
};
ProcMemory parse_status_memory(const std::string& text);

/// MemAvailable from the text of /proc/meminfo, in bytes (0 if absent).
std::uint64_t parse_mem_available(const std::string& text);

/// The file's whole text ("" if it cannot be read).
std::string read_text(const std::string& path);

/// The processes whose parent is `parent` (from /proc/*/stat), in pid order.
std::vector<pid_t> children_of(pid_t parent);

/// One thread of a process: its id, name and CPU ticks so far.
struct ThreadCpu {
  pid_t tid = 0;
  std::string name;
  std::uint64_t cpu_ticks = 0;
};
std::vector<ThreadCpu> threads_of(pid_t pid);

/// The command line of `pid` as its arguments.
std::vector<std::string> cmdline_of(pid_t pid);

/// CPU seconds (user + system) process `pid` has used so far, from /proc/PID/stat; 0 if it is gone.
double cpu_seconds(pid_t pid);

/// MemAvailable of /proc/meminfo now, in bytes (0 if it cannot be read).
std::uint64_t mem_available();

/// The 1-, 5- and 15-minute load averages of /proc/loadavg, as "a b c".
std::string load_average();

}  // namespace usar::bench
