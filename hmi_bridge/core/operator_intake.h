#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "hmi_bridge/core/commands.h"
#include "hmi_bridge/core/rate_limiter.h"

namespace usar::bridge {

/// A command that did not decode (e.g. an out-of-range enum): its header and why.
struct MalformedCommand {
  CommandHeader h;
  std::string why;
};

/// One operator message as it reached the bridge, for the CommandGateway: a decoded command or a
/// malformed one, from WebSocket client `ws_client` (0: DDS). `refusal` set: refused before the
/// gateway looked at it (rate limit, full queue), to be answered with this reason.
struct IntakeItem {
  std::variant<OperatorCommand, MalformedCommand> message;
  std::uint64_t ws_client = 0;
  std::optional<std::string> refusal;
};

/// The header of the command or malformed message `i` carries.
const CommandHeader& header(const IntakeItem& i);

/// What the bridge takes in from operators before the CommandGateway decides on it (issue 21,
/// item 7: one operator's flood must not delay another). First the per-operator rate limit
/// (OperatorRateLimiter), before any validation or per-command state: a command refused without
/// a reply costs one table lookup and is only counted (take_silent_refusals()); the first refusal
/// of each report window is handed on to be answered. Then a FIFO per operator, bounded
/// (`queue_per_operator`; a command that finds its operator's queue full is refused with a
/// reply). The gateway is fed in rounds: round() takes the refusals to answer, then the oldest
/// message of every operator that has one waiting, operators in turn (the operator after the
/// previous round's first starts), so a command waits for at most one message of each other
/// operator per message of its own operator in front of it, whatever another operator's backlog.
/// Not thread-safe: its owner serialises the calls (pushes come from DDS and WebSocket threads).
class OperatorIntake {
 public:
  using Clock = std::chrono::steady_clock;

  struct Options {
    RateLimitConfig rate_limit;                        ///< per operator
    bool lockstep = false;                             ///< never rate limited (trials must not depend on wall time)
    std::size_t queue_per_operator = kQueuePerOperator;  ///< messages waiting per operator
  };
  static constexpr std::size_t kQueuePerOperator = 1024;

  enum class Outcome {
    kQueued,           ///< waits for its operator's turn
    kRefused,          ///< refused (rate limit or full queue), its reply handed on by the next round()
    kRefusedSilently,  ///< over the rate limit within a reported window: counted, never answered
  };

  /// The rate limit's answer for one message (before it is even decoded).
  struct Admission {
    Outcome outcome = Outcome::kQueued;  ///< kQueued: admitted, hand it to queue()
    std::optional<std::string> refusal;  ///< kRefused: the reply's reason, to queue() with the message
  };

  explicit OperatorIntake(const Options& o);

  /// The rate limit for one message of `operator_id` arriving at `now`; kRefusedSilently: counted
  /// here, drop the message.
  Admission admit(const std::string& operator_id, Clock::time_point now);
  /// Queues a message admit() admitted, or one it refused with a reply (`item.refusal` set: answered
  /// by the next round). An admitted message whose operator's queue is full is refused with a reply.
  Outcome queue(IntakeItem item);
  /// admit(), then queue() unless refused silently.
  Outcome push(IntakeItem item, Clock::time_point now);
  /// The next round: refusals to answer first, then one message of each waiting operator, in
  /// turn; empty when nothing waits. Each operator's messages come out in the order pushed.
  std::vector<IntakeItem> round();
  /// Commands refused without a reply since the last call, by operator (to count as rejections).
  std::map<std::string, std::uint64_t> take_silent_refusals();

  /// Messages waiting (refusals to answer included).
  std::size_t waiting() const { return waiting_ + refused_.size(); }
  /// Whether round() or take_silent_refusals() has anything.
  bool has_work() const { return waiting() > 0 || !silent_.empty(); }
  const OperatorRateLimiter& rate_limiter() const { return limiter_; }

 private:
  Options options_;
  OperatorRateLimiter limiter_;
  std::map<std::string, std::deque<IntakeItem>> queues_;  ///< only operators with a message waiting
  std::optional<std::string> last_first_;                 ///< the previous round's first operator
  std::vector<IntakeItem> refused_;
  std::map<std::string, std::uint64_t> silent_;
  std::size_t waiting_ = 0;
};

}  // namespace usar::bridge
