#pragma once

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <istream>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/core/sim_time.h"

namespace usar::lockstep {

/// A cheap 64-bit digest (FNV-1a) of what a lockstep participant decided from at one tick, so that
/// two runs of the same trial can be compared tick by tick (sim.clock.lockstep_digest_dir,
/// usar_lockstep_diff). Doubles are digested by their bits: two runs agree only if every value is
/// bit for bit the same, which is what the lockstep promises.
class Digest {
 public:
  Digest& add(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) byte(static_cast<unsigned char>(v >> (8 * i)));
    return *this;
  }
  Digest& add(double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    return add(bits);
  }
  Digest& add(std::string_view s) {
    add(static_cast<std::uint64_t>(s.size()));
    for (char c : s) byte(static_cast<unsigned char>(c));
    return *this;
  }
  Digest& add(const char* s) { return add(std::string_view(s)); }
  Digest& add(bool b) { return add(static_cast<std::uint64_t>(b ? 1 : 0)); }
  Digest& add(int v) { return add(static_cast<std::uint64_t>(static_cast<std::int64_t>(v))); }
  Digest& add(std::int64_t v) { return add(static_cast<std::uint64_t>(v)); }
  Digest& add(std::uint32_t v) { return add(static_cast<std::uint64_t>(v)); }
  std::uint64_t value() const { return h_; }

 private:
  void byte(unsigned char c) {
    h_ ^= c;
    h_ *= 1099511628211ULL;
  }
  std::uint64_t h_ = 14695981039346656037ULL;
};

/// One line of a digest log: at `tick`, process `process` had `input` with digest `digest`;
/// `detail` is a short human-readable summary (may be empty).
struct DigestLine {
  Tick tick = 0;
  std::string process;
  std::string input;
  std::uint64_t digest = 0;
  std::string detail;
};

/// Writes one process's digest log (`<tick> <process> <input> <digest hex> [detail]`, one line
/// a record) to a file. Off (no file) unless opened; record() is then a no-op. Not thread-safe:
/// its owner serialises the calls.
class DigestLog {
 public:
  DigestLog() = default;
  /// Opens `file` for `process` (truncates it); throws std::runtime_error if it cannot.
  DigestLog(const std::string& file, std::string process);
  ~DigestLog();
  DigestLog(const DigestLog&) = delete;
  DigestLog& operator=(const DigestLog&) = delete;

  /// Opens `file` for `process` (truncates it; closes one open before); throws std::runtime_error if it cannot.
  void open(const std::string& file, std::string process);
  bool on() const { return file_ != nullptr; }
  /// One record (no-op when off). Spaces in `input` are replaced by '_'; `detail` is kept to one line.
  void record(Tick tick, std::string_view input, std::uint64_t digest, std::string_view detail = {});
  /// Flushes what was recorded to the file.
  void flush();

 private:
  std::FILE* file_ = nullptr;
  std::string process_;
};

/// Reads a digest log; lines that are not records are skipped.
std::vector<DigestLine> read_digest_lines(std::istream& in);

/// Where two runs' digest logs first differ.
struct Divergence {
  Tick tick = 0;
  std::string process;
  std::string input;
  std::string a_detail;  ///< run A's summary at that tick ("(none)" when A has no such record)
  std::string b_detail;
  int others_at_tick = 0;  ///< further inputs that differ at the same tick
};

/// The first tick at which runs `a` and `b` differ, and in which process and input. Records are
/// keyed by (tick, process, input); several with one key are compared as a set (their order of
/// arrival may differ without the content differing). A key only one run has counts as a
/// difference up to the last tick both runs logged for that process (a run that stopped earlier
/// is not a difference). None if they agree.
std::optional<Divergence> first_divergence(const std::vector<DigestLine>& a, const std::vector<DigestLine>& b);

/// The divergence as one line, e.g. "first difference at tick 1205 (120.5 s): operator
/// view.online (A: robot_1 robot_2 | B: robot_1); 2 more input(s) differ at that tick".
std::string describe(const Divergence& d, double tick_s);

}  // namespace usar::lockstep
