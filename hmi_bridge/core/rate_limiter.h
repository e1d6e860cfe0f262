#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <unordered_map>

namespace usar::bridge {

/// Per-operator command rate limits (profile `hmi.rate_limit`).
struct RateLimitConfig {
  bool enabled = true;              ///< off in lockstep regardless (trials must not depend on wall time)
  double commands_per_s = 100.0;    ///< sustained rate admitted per operator id
  double burst = 200.0;             ///< commands an idle operator may send at once
  double refusal_report_s = 1.0;    ///< under a flood, one refusal reply per operator per this period
};

/// The most commands the limit `c` admits of one operator whose commands reached the bridge
/// within `span_s` seconds (from the first to the last, on the bridge's clock: when its receiving
/// thread took them): the burst and the rate over that span (unbounded when disabled). The span is
/// the bridge's, not the sender's: a flood written for 10 s that the bridge receives over 10.16 s
/// (its receive thread 160 ms behind by the end) may have 200 + 100 x 10.16 = 1,216 admitted.
double most_admitted(const RateLimitConfig& c, double span_s);

/// A token bucket: `rate` tokens per second up to `capacity`; each admitted event takes one.
/// Starts full. Plain arithmetic on the given time points: no clock, no allocation.
class TokenBucket {
 public:
  using Clock = std::chrono::steady_clock;

  TokenBucket(double rate, double capacity, Clock::time_point now);
  /// Takes a token if one is there at `now`; false (nothing taken) if the bucket is empty.
  bool take(Clock::time_point now);
  /// Tokens available at `now` (refills first).
  double tokens(Clock::time_point now);

 private:
  void refill(Clock::time_point now);

  double rate_;
  double capacity_;
  double tokens_;
  Clock::time_point last_;
};

/// The rate limit of every operator: one token bucket per operator id, and how a refusal is
/// reported. Under a flood only the first refusal of each `refusal_report_s` window gets a reply
/// (RateVerdict::kRefuseWithReply, whose reason names the limit and how many commands were
/// refused without a reply since the previous report); the rest are kRefuseSilently: counted,
/// never answered, so a flood cannot turn into a storm of replies. Not thread-safe.
class OperatorRateLimiter {
 public:
  using Clock = std::chrono::steady_clock;

  enum class Verdict { kAdmit, kRefuseWithReply, kRefuseSilently };
  struct Decision {
    Verdict verdict = Verdict::kAdmit;
    std::string reason;               ///< kRefuseWithReply: "rate limit: 100 commands/s for operator 'x' ..."
  };

  /// `what`: what the limit counts, for the refusal's reason ("commands", "replays").
  explicit OperatorRateLimiter(const RateLimitConfig& c, std::string what = "commands");

  /// Admits or refuses one command of `operator_id` arriving at `now`.
  Decision admit(const std::string& operator_id, Clock::time_point now);
  /// Commands refused so far, of every operator (with or without a reply).
  std::uint64_t refused() const { return refused_; }
  /// Operators tracked: those with a bucket that is not full or refusals still to report (the
  /// others are forgotten: a full bucket equals a new one).
  std::size_t tracked() const { return operators_.size(); }
  const RateLimitConfig& config() const { return config_; }

 private:
  struct Operator {
    TokenBucket bucket;
    Clock::time_point last_report{};
    bool reported = false;
    std::uint64_t unreported = 0;     ///< refused without a reply since the last report
  };
  void forget_idle(Clock::time_point now);

  RateLimitConfig config_;
  std::string what_;
  std::unordered_map<std::string, Operator> operators_;
  std::uint64_t refused_ = 0;
  Clock::time_point last_sweep_{};
};

}  // namespace usar::bridge
