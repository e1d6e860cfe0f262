#include "trials/core/sample_schedule.h"

#include <algorithm>

namespace usar::trials {

SampleSchedule::Decision SampleSchedule::close_tick(Tick k, double coverage) {
  Decision d;
  const double ts = static_cast<double>(k) * params_.tick_s;
  const bool reached = coverage >= params_.halt_coverage;
  const bool over = ts >= params_.duration_s - 1e-6;
  if (ts + 1e-6 >= next_sample_s_ || reached || over) {
    d.take_sample = true;
    d.sample_t_s = (reached || over) ? std::min(ts, params_.duration_s) : next_sample_s_;
    while (next_sample_s_ <= ts + 1e-6) next_sample_s_ += params_.sample_period_s;
  }
  if (reached || over) {
    d.finished = true;
    d.halted_on_coverage = reached && !over;
    d.sim_s = ts;
  }
  return d;
}

}  // namespace usar::trials
