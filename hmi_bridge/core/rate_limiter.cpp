#include "hmi_bridge/core/rate_limiter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace usar::bridge {

double most_admitted(const RateLimitConfig& c, double span_s) {
  if (!c.enabled) return std::numeric_limits<double>::infinity();
  return c.burst + c.commands_per_s * std::max(0.0, span_s);
}

TokenBucket::TokenBucket(double rate, double capacity, Clock::time_point now)
    : rate_(rate), capacity_(capacity), tokens_(capacity), last_(now) {}

void TokenBucket::refill(Clock::time_point now) {
  if (now <= last_) return;  // time never runs backwards for a bucket
  const double dt = std::chrono::duration<double>(now - last_).count();
  tokens_ = std::min(capacity_, tokens_ + dt * rate_);
  last_ = now;
}

bool TokenBucket::take(Clock::time_point now) {
  refill(now);
  if (tokens_ < 1.0) return false;
  tokens_ -= 1.0;
  return true;
}

double TokenBucket::tokens(Clock::time_point now) {
  refill(now);
  return tokens_;
}

OperatorRateLimiter::OperatorRateLimiter(const RateLimitConfig& c, std::string what)
    : config_(c), what_(std::move(what)) {}

namespace {

std::string number(double v) {
  const double r = std::round(v);
  if (std::abs(v - r) < 1e-9) return std::to_string(static_cast<long long>(r));
  std::string s = std::to_string(v);
  s.erase(s.find_last_not_of('0') + 1);
  return s;
}

}  // namespace

OperatorRateLimiter::Decision OperatorRateLimiter::admit(const std::string& operator_id, Clock::time_point now) {
  if (!config_.enabled) return {};
  forget_idle(now);
  auto it = operators_.find(operator_id);
  if (it == operators_.end())
    it = operators_.emplace(operator_id, Operator{TokenBucket(config_.commands_per_s, config_.burst, now)}).first;
  Operator& op = it->second;
  if (op.bucket.take(now)) return {};
  ++refused_;
  const auto window = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config_.refusal_report_s));
  if (op.reported && now - op.last_report < window) {
    ++op.unreported;
    return {Verdict::kRefuseSilently, {}};
  }
  Decision d{Verdict::kRefuseWithReply,
             "rate limit: " + number(config_.commands_per_s) + " " + what_ + "/s for operator '" + operator_id +
                 "' (burst " + number(config_.burst) + "); further " + what_ + " refused within " +
                 number(config_.refusal_report_s) + " s get no reply; " + std::to_string(op.unreported) +
                 " refused without a reply since the last report"};
  op.reported = true;
  op.last_report = now;
  op.unreported = 0;
  return d;
}

// An operator whose bucket is full again, whose report window is over and who has no refusal
// left to report is indistinguishable from one never seen: forgotten, so the table holds only
// operators active within ~burst/rate s (and those with refusals still to report).
void OperatorRateLimiter::forget_idle(Clock::time_point now) {
  if (now - last_sweep_ < std::chrono::seconds(1)) return;
  last_sweep_ = now;
  const auto window = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config_.refusal_report_s));
  for (auto it = operators_.begin(); it != operators_.end();) {
    const bool window_over = !it->second.reported || now - it->second.last_report >= window;
    if (window_over && it->second.unreported == 0 && it->second.bucket.tokens(now) >= config_.burst)
      it = operators_.erase(it);
    else
      ++it;
  }
}

}  // namespace usar::bridge
