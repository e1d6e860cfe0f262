#pragma once

#include <cstdio>
#include <optional>
#include <string>

/// A long run's progress line with its ETA, one implementation for every tool that prints one
/// (`./usar bench fleet`, `./usar faults`, `./usar soak`): the clock text, the time left, and
/// where the line goes (in place on a terminal, a plain line now and then otherwise).
namespace usar::progress {

/// `s` seconds as "m:ss", rounded to the second; a negative time as "0:00".
std::string clock_text(double s);

/// The seconds left of `total` steps after `done` of them took `elapsed_s`, at the mean pace so
/// far; nothing before the first step is done.
std::optional<double> seconds_left(int done, int total, double elapsed_s);

/// "ETA m:ss" for `left_s` seconds left (clock_text), "ETA ?" for nothing.
std::string eta_text(std::optional<double> left_s);

/// Prints a progress line: on a terminal in place (each line overwrites the last), otherwise one
/// plain line at most every `plain_every_s` seconds of the caller's clock (and when forced), so a
/// log gets a line now and then, not thousands. Not thread-safe.
class Printer {
 public:
  Printer(std::FILE* out, bool tty, double plain_every_s) : out_(out), tty_(tty), every_s_(plain_every_s) {}
  /// Shows `line` at time `t_s`; `force`: a plain line even within `plain_every_s` of the last.
  void show(const std::string& line, double t_s, bool force = false);
  /// Ends the line in place with a newline (a terminal's; nothing otherwise), before other output.
  void finish();

 private:
  std::FILE* out_;
  bool tty_;
  double every_s_;
  std::optional<double> last_plain_s_;
  bool in_place_ = false;
};

}  // namespace usar::progress
