#pragma once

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

inline Line debug(std::string_view c) { return Line(Level::kDebug, c); }
inline Line info(std::string_view c) { return Line(Level::kInfo, c); }
inline Line warn(std::string_view c) { return Line(Level::kWarn, c); }
inline Line error(std::string_view c) { return Line(Level::kError, c); }

}  // namespace usar::log
