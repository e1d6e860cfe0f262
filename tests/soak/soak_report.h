#pragma once

#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

namespace usar::soak {

// The soak's samples and its verdict (`./usar soak`, docs/reliability.md): plain C++, no DDS,
// so the rules are tested on their own (soak_report_test).

/// One measurement. `kind`:
///   rss_kib          a process's resident set (KiB); `pid` says which incarnation
///   deadline_misses  deadlines a process's robots missed so far (the sim's command-deadline
///                    counter of SimRobotState_ plus the controllers' stale-sensor stops)
///   journal_bytes    a journal's size
///   journal_compactions  compactions of that journal seen so far (its `.1` renewed, or it shrank)
///   map_kib          memory a process's maps hold, sampled with its rss_kib at the same t_s: a
///                    controller process's robots' (RobotStatus_.map_kib, summed), the bridge's
///                    merged map and searched area (FleetState_.map_kib)
struct Sample {
  double t_s = 0;  ///< wall seconds since the fleet was up
  std::string kind;
  std::string name;  ///< process ("sim", "robot_7", "intervention", "hmi", "launch") or journal
  long pid = 0;
  std::uint64_t value = 0;
};

/// One CSV line "t_s,kind,name,pid,value" (t_s with 0.1-s resolution), ending in '\n'.
std::string to_csv(const Sample& s);
/// The header line written before the samples.
inline constexpr const char* kCsvHeader = "t_s,kind,name,pid,value\n";
/// Reads a samples file (header first). Throws std::runtime_error naming `what`, the line and
/// what is wrong on a malformed line or an unknown kind.
std::vector<Sample> read_samples(std::istream& in, const std::string& what);

/// What passes.
struct Limits {
  double warmup_s = 120;        ///< RSS and misses are compared from here on
  double max_growth_pct = 5.0;  ///< RSS at the end vs after warm-up
  std::uint64_t max_misses = 0;  ///< deadline misses after warm-up, per process
  /// Per journal: the configured compaction threshold (bytes). The services compact a journal
  /// once it holds more than max(threshold, 2 x what its last compaction kept)
  /// (common/journal users: a large kept state is not rewritten at every append). A journal
  /// passes if it was compacted at least once and never held more than that bound (with the
  /// largest kept size sampled) + `journal_slack_bytes`.
  std::map<std::string, std::uint64_t> journal_threshold;
  std::uint64_t journal_slack_bytes = 16 * 1024;  ///< one batch appended past the threshold
  int window = 3;  ///< samples averaged at each end (RSS is noisy sample to sample)
};

struct ProcessRow {
  std::string name;
  double rss_warm_kib = 0, rss_end_kib = 0, growth_pct = 0;
  /// A process's maps (a controller's robots', the bridge's) at the same two ends (0: it reports
  /// none). The maps grow with what the robots have seen, up to the arena (docs/performance.md,
  /// "Map memory"), so such a process's growth is that of its RSS net of its maps.
  double map_warm_kib = 0, map_end_kib = 0;
  bool has_maps = false;
  std::uint64_t misses = 0;  ///< after warm-up
  int incarnations = 0;      ///< distinct pids seen (1 = never restarted)
  bool pass = false;
  std::string why;  ///< empty if it passed
};

struct JournalRow {
  std::string name;
  std::uint64_t max_bytes = 0, end_bytes = 0, threshold = 0, compactions = 0;
  /// The size sampled right after a compaction was seen (>= what it kept): first, last, largest.
  std::uint64_t kept_first = 0, kept_last = 0, kept_max = 0;
  std::uint64_t bound = 0;  ///< max(threshold, 2 x kept_max) + slack
  bool pass = false;
  std::string why;
};

struct Report {
  std::vector<ProcessRow> processes;  ///< by name, in natural order (robot_2 before robot_10)
  std::vector<JournalRow> journals;
  double first_s = 0, last_s = 0;
  bool pass = false;
};

/// The verdict: every process's RSS growth (net of its robots' maps where it reports them) and
/// misses, every journal bounded. A process first
/// sampled after the warm-up, or with fewer samples than the window, fails (nothing to compare).
Report summarise(const std::vector<Sample>& samples, const Limits& limits);

/// The report as a Markdown table plus one PASS/FAIL line per rule and overall.
std::string format(const Report& r, const Limits& limits);

}  // namespace usar::soak
