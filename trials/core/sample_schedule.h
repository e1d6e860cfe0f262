#pragma once

#include "common/core/sim_time.h"

namespace usar::trials {

/// When a trial takes its rows and when it ends, decided at each closed tick
/// of the ground-truth stream (thesis 5.3.4: a row every sample period; halt
/// on the level's coverage or at the study's duration).
class SampleSchedule {
 public:
  struct Params {
    double tick_s = 0.05;           ///< sim seconds per tick
    double duration_s = 1800.0;     ///< sim seconds of the whole trial
    double sample_period_s = 60.0;  ///< sim seconds between two rows
    double halt_coverage = 0.80;    ///< coverage (0..1) at which the trial halts
  };

  /// What closing one tick decided.
  struct Decision {
    bool take_sample = false;  ///< take a row now
    double sample_t_s = 0.0;   ///< the row's time, s (a period boundary, or the halt time)
    bool finished = false;     ///< the trial is over with this tick
    bool halted_on_coverage = false;  ///< over because coverage reached the halt (before the duration)
    double sim_s = 0.0;        ///< the tick's sim time, s
  };

  explicit SampleSchedule(const Params& p) : params_(p) {}

  /// Tick `k` is complete with `coverage` (0..1) observed through it; ticks come in order.
  Decision close_tick(Tick k, double coverage);

 private:
  Params params_;
  double next_sample_s_ = 0.0;
};

}  // namespace usar::trials
