#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <sstream>
#include <string>
#include <string_view>

namespace usar::log {

enum class Level { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3 };

/// Parses "debug" | "info" | "warn" | "error"; throws std::invalid_argument quoting the bad string.
Level parse_level(std::string_view s);

/// Global threshold (default info; the USAR_LOG_LEVEL environment variable sets it at start).
void set_level(Level level);
Level level();

/// Writes one line "<LEVEL> <component>: <message>" to stderr, atomically.
/// Not for the control loop: it formats and may block on the terminal.
void write(Level level, std::string_view component, std::string_view message);

/// Streams a message: usar::log::Line(Level::kInfo, "sim") << "tick " << k;
class Line {
 public:
  Line(Level lvl, std::string_view component) : level_(lvl), component_(component) {}
  ~Line() {
    if (level_ >= level()) write(level_, component_, out_.str());
  }
  Line(const Line&) = delete;
  Line& operator=(const Line&) = delete;
  template <class T>
  Line& operator<<(const T& v) {
    if (level_ >= level()) out_ << v;
    return *this;
  }

 private:
  Level level_;
  std::string component_;
  std::ostringstream out_;
};

/// Rate limit for messages caused by outside input (a flood of bad samples
/// must not flood stderr, or slow the thread that writes it): at most one
/// message per `period` for each key (for example the sending robot), with the
/// count of those held back. Not thread-safe (call it under the caller's lock).
class Throttle {
 public:
  using Clock = std::chrono::steady_clock;
  explicit Throttle(Clock::duration period, std::size_t max_keys = 1024) : period_(period), max_keys_(max_keys) {}
  /// True if a message for `key` may be written now; `*suppressed` (if given)
  /// receives how many were held back since the last one written.
  bool allow(const std::string& key, Clock::time_point now, std::uint64_t* suppressed = nullptr);
  bool allow(const std::string& key, std::uint64_t* suppressed = nullptr) { return allow(key, Clock::now(), suppressed); }

 private:
  struct Entry {
    Clock::time_point last{};
    std::uint64_t held = 0;
    bool written = false;
  };
  Clock::duration period_;
  std::size_t max_keys_;  ///< beyond this many keys, all new keys share one entry
  std::map<std::string, Entry> entries_;
};

inline Line debug(std::string_view c) { return Line(Level::kDebug, c); }
inline Line info(std::string_view c) { return Line(Level::kInfo, c); }
inline Line warn(std::string_view c) { return Line(Level::kWarn, c); }
inline Line error(std::string_view c) { return Line(Level::kError, c); }

}  // namespace usar::log
