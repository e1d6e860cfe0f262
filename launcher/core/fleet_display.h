#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace usar::launch {

/// How urgently a robot's row asks for the operator, most urgent first (the table's sort order).
enum class Urgency {
  kServiceDown = 0,    ///< its controller process is restarting or down
  kStopped,            ///< safe-stopped (stop reason set)
  kOffline,            ///< the intervention service reports it offline
  kNeedsAttention,     ///< an alert asks for the operator
  kOperatorInControl,  ///< the operator drives it
  kNoStatus,           ///< nothing heard from it yet
  kOk,
};

/// One robot as the launcher's display shows it: plain values, already decoded from DDS.
struct RobotView {
  std::string id;           ///< "robot_1"
  bool has_status = false;  ///< false: no RobotStatus yet (mode, behaviour and speed are unknown)
  std::string mode;         ///< "autonomous", "shared", ...
  std::string behaviour;    ///< "explore", ...
  double speed_mps = 0.0;   ///< linear speed (m/s)
  Urgency urgency = Urgency::kOk;
  std::string attention;    ///< "ok", "NEEDS ATTENTION", "STOPPED", "restarting", ...
  std::string alert;        ///< newest alert or reason in full ("" if none); the table shortens it
};

/// Everything one frame shows.
struct FleetView {
  std::string title;                  ///< "USAR Teleautonomy: default, 3 robots"
  std::string console_url;            ///< "http://127.0.0.1:8080/" ("" if the profile has no console)
  std::string clock;                  ///< "sim t=12.3 s  1.0x" or "sim: waiting for the clock"
  std::vector<std::string> services;  ///< one note per service that is not running ("hmi restarting (1st time ...)")
  std::vector<RobotView> robots;      ///< any order: the display sorts them
};

/// The live table for a terminal of `width` x `height` characters: a header of at most
/// five lines (title, console URL, clock + summary, service notes, column heads), then one
/// row per robot, most urgent first, then robots in natural id order (robot_2 before
/// robot_10). When the robots do not fit, the last line says "+N more: ..." with their
/// counts by state, so the frame is never taller than `height` and no line is wider than
/// `width` (long alerts are cut with "...", a leading robot id is dropped). Pure: same input, same lines.
std::vector<std::string> render_table(const FleetView& view, int width, int height);

/// One line for logs (not a TTY): "summary | sim t=.. | 3 robots: 2 ok, 1 NEEDS ATTENTION | hmi restarting ...".
std::string summary_line(const FleetView& view);

/// Counts by state, most urgent first: "1 stopped, 2 ok" (states with no robot are left out).
std::string state_counts(const std::vector<RobotView>& robots);

/// `text` cut to at most `max` characters, ending in "..." when cut (bytes: the services log ASCII).
std::string shorten(std::string_view text, std::size_t max);

/// Whether a child's output line is shown under the table on a TTY: lines in the services'
/// log format (common/core/log.h, "<LEVEL> component: ...") at WARN or ERROR, and any line
/// not in that format (a crash message, a library's own output); DEBUG and INFO are not.
bool show_on_tty(std::string_view line);

/// How usar_launch shows the run.
enum class DisplayMode {
  kTable,    ///< a terminal: the live table redrawn in place, WARN+ service lines below it
  kSummary,  ///< not a terminal (CI, a log file): every service line, and one summary line every 10 s
  kVerbose,  ///< --verbose: every service line and the status block every launch.status_period_s
};

/// kVerbose if `verbose`; else kTable when stdout is a terminal and TERM is set and not "dumb"
/// (`term` may be null); else kSummary.
DisplayMode display_mode(bool verbose, bool stdout_is_tty, const char* term);

/// True if `a` sorts before `b` with numbers compared by value ("robot_2" < "robot_10").
bool natural_less(std::string_view a, std::string_view b);

}  // namespace usar::launch
