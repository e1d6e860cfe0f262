#pragma once

#include <deque>
#include <mutex>
#include <string>
#include <string_view>

#include "launcher/core/fleet_display.h"
#include "launcher/monitor.h"

namespace usar::launch {

/// Draws the run on usar_launch's stdout in one DisplayMode (launcher/core/fleet_display.h):
/// the live table redrawn in place on a terminal (ANSI cursor home, clear to end), a summary
/// line every 10 s otherwise, or today's status block with --verbose.
class LiveDisplay {
 public:
  /// `monitor` may be null (--quiet, launch.status_period_s 0): then only service lines are shown.
  LiveDisplay(DisplayMode mode, std::string title, std::string console_url, const StatusMonitor* monitor,
              double status_period_s);

  /// A child's output line (any thread): printed as "name | line" (kSummary, kVerbose), or kept
  /// for the lines under the table when show_on_tty (kTable).
  void on_child_line(const std::string& name, std::string_view line);

  /// Draws what is due at `now_s` (seconds since the start, steady clock).
  void tick(double now_s);

  /// Draws the last frame (kTable) and forgets the monitor; from then on the lines a terminal
  /// shows are printed as they come, below the frame. Call it before the monitor goes.
  void finish();

  static constexpr double kSummaryPeriodS = 10.0;

 private:
  void draw_table();
  DisplayMode mode_;
  std::string title_;
  std::string console_url_;
  const StatusMonitor* monitor_;
  double period_s_;
  double next_s_;
  std::mutex mutex_;
  bool finished_ = false;
  std::deque<std::string> kept_;  ///< kTable: the newest WARN+ service lines
};

}  // namespace usar::launch
