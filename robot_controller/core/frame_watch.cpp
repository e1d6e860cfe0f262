#include "robot_controller/core/frame_watch.h"

#include <cstdio>

namespace usar::controller {

StaleWatch::Verdict StaleWatch::check(double age_s, double timeout_s, Clock::time_point now) {
  if (age_s < timeout_s) return Verdict::kFresh;
  if (stale_ && now - last_stop_ < kRepeat) return Verdict::kQuiet;
  const bool first = !stale_;
  stale_ = true;
  last_stop_ = now;
  return first ? Verdict::kFirstStop : Verdict::kStop;
}

TickOutput stale_stop(TickOutput last, double age_s, double timeout_s, bool deadline_missed) {
  char why[200];
  std::snprintf(why, sizeof why,
                "sensor data stale: no frame for %.2f s (timeout %.2f s%s): stopped until frames return", age_s,
                timeout_s, deadline_missed ? ", DDS deadline missed" : "");
  last.stop_reason = why;
  last.command = {};
  last.blended = {};
  last.notes.clear();
  return last;
}

}  // namespace usar::controller
