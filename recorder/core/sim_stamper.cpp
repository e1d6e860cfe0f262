#include "recorder/core/sim_stamper.h"

#include <algorithm>
#include <utility>

namespace usar::recorder {

std::vector<Sample> SimStamper::release(std::uint64_t t) {
  std::vector<Sample> out = std::move(pending_);
  pending_.clear();
  for (auto& s : out) s.log_ns = s.publish_ns = t;
  return out;
}

std::vector<Sample> SimStamper::on_clock(std::uint64_t sim_ns) {
  const bool first = !now_;
  now_ = first ? sim_ns : std::max(*now_, sim_ns);
  return first ? release(sim_ns) : std::vector<Sample>{};
}

std::vector<Sample> SimStamper::on_sample(Sample s) {
  std::vector<Sample> out;
  if (now_) {
    s.log_ns = s.publish_ns = *now_;
    out.push_back(std::move(s));
    return out;
  }
  pending_.push_back(std::move(s));
  if (pending_.size() >= max_pending_) {
    now_ = 0;  // no clock: the sim's start, from now on until one comes
    return release(0);
  }
  return out;
}

std::vector<Sample> SimStamper::finish() { return release(0); }

}  // namespace usar::recorder
