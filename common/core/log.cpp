#include "common/core/log.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

namespace usar::log {
namespace {

Level initial_level() {
  const char* env = std::getenv("USAR_LOG_LEVEL");
  if (env == nullptr || *env == '\0') return Level::kInfo;
  try {
    return parse_level(env);
  } catch (const std::invalid_argument&) {
    return Level::kInfo;
  }
}

std::atomic<Level>& threshold() {
  static std::atomic<Level> t{initial_level()};
  return t;
}

std::mutex& write_mutex() {
  static std::mutex m;
  return m;
}

const char* tag(Level l) {
  switch (l) {
    case Level::kDebug: return "DEBUG";
    case Level::kInfo: return "INFO ";
    case Level::kWarn: return "WARN ";
    case Level::kError: return "ERROR";
  }
  return "?    ";
}

}  // namespace

Level parse_level(std::string_view s) {
  if (s == "debug") return Level::kDebug;
  if (s == "info") return Level::kInfo;
  if (s == "warn") return Level::kWarn;
  if (s == "error") return Level::kError;
  throw std::invalid_argument("unknown log level '" + std::string(s) + "' (allowed: debug, info, warn, error)");
}

void set_level(Level l) { threshold().store(l); }
Level level() { return threshold().load(std::memory_order_relaxed); }

void write(Level l, std::string_view component, std::string_view message) {
  std::lock_guard<std::mutex> lock(write_mutex());
  std::fprintf(stderr, "%s %.*s: %.*s\n", tag(l), static_cast<int>(component.size()), component.data(),
               static_cast<int>(message.size()), message.data());
  std::fflush(stderr);
}

bool Throttle::allow(const std::string& key, Clock::time_point now, std::uint64_t* suppressed) {
  auto it = entries_.find(key);
  if (it == entries_.end()) {
    const std::string k = entries_.size() < max_keys_ ? key : std::string("\x01other");
    it = entries_.try_emplace(k).first;
  }
  Entry& e = it->second;
  if (e.written && now - e.last < period_) {
    ++e.held;
    return false;
  }
  if (suppressed) *suppressed = e.held;
  e.written = true;
  e.last = now;
  e.held = 0;
  return true;
}

}  // namespace usar::log
