#include "hmi_bridge/core/operator_intake.h"

#include <utility>

#include "common/core/overloaded.h"

namespace usar::bridge {

const CommandHeader& header(const IntakeItem& i) {
  return std::visit(Overloaded{[](const OperatorCommand& c) -> const CommandHeader& { return header(c); },
                               [](const MalformedCommand& m) -> const CommandHeader& { return m.h; }},
                    i.message);
}

OperatorIntake::OperatorIntake(const Options& o)
    : options_(o), limiter_([&] {
        RateLimitConfig r = o.rate_limit;
        r.enabled = r.enabled && !o.lockstep;  // a wall-clock limit would make lockstep trials machine-dependent
        return r;
      }()) {}

OperatorIntake::Admission OperatorIntake::admit(const std::string& operator_id, Clock::time_point now) {
  auto d = limiter_.admit(operator_id, now);
  switch (d.verdict) {
    case OperatorRateLimiter::Verdict::kAdmit:
      return {};
    case OperatorRateLimiter::Verdict::kRefuseWithReply:
      return {Outcome::kRefused, std::move(d.reason)};
    case OperatorRateLimiter::Verdict::kRefuseSilently:
      break;
  }
  ++silent_[operator_id];
  return {Outcome::kRefusedSilently, {}};
}

OperatorIntake::Outcome OperatorIntake::queue(IntakeItem item) {
  if (item.refusal) {
    refused_.push_back(std::move(item));
    return Outcome::kRefused;
  }
  const std::string& op = header(item).operator_id;
  auto& q = queues_[op];
  if (q.size() >= options_.queue_per_operator) {
    item.refusal = "the bridge has " + std::to_string(q.size()) + " commands of operator '" + op +
                   "' waiting (at most " + std::to_string(options_.queue_per_operator) +
                   "); refused, send it again once earlier ones are answered";
    refused_.push_back(std::move(item));
    return Outcome::kRefused;
  }
  q.push_back(std::move(item));
  ++waiting_;
  return Outcome::kQueued;
}

OperatorIntake::Outcome OperatorIntake::push(IntakeItem item, Clock::time_point now) {
  Admission a = admit(header(item).operator_id, now);
  if (a.outcome == Outcome::kRefusedSilently) return a.outcome;
  item.refusal = std::move(a.refusal);
  return queue(std::move(item));
}

std::vector<IntakeItem> OperatorIntake::round() {
  std::vector<IntakeItem> out = std::move(refused_);
  refused_.clear();
  if (queues_.empty()) return out;
  // Operators in turn: this round starts after the previous round's first operator.
  auto start = last_first_ ? queues_.upper_bound(*last_first_) : queues_.begin();
  if (start == queues_.end()) start = queues_.begin();
  last_first_ = start->first;
  out.reserve(out.size() + queues_.size());
  auto serve = [&](auto it) {
    out.push_back(std::move(it->second.front()));
    it->second.pop_front();
    --waiting_;
    return it->second.empty() ? queues_.erase(it) : std::next(it);
  };
  // Those from `start` to the end, then those before it (erasing keeps the other iterators valid).
  const std::string first = start->first;
  for (auto it = start; it != queues_.end();) it = serve(it);
  for (auto it = queues_.begin(); it != queues_.end() && it->first < first;) it = serve(it);
  return out;
}

std::map<std::string, std::uint64_t> OperatorIntake::take_silent_refusals() {
  std::map<std::string, std::uint64_t> out;
  out.swap(silent_);
  return out;
}

}  // namespace usar::bridge
