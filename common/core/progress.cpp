#include "common/core/progress.h"

#include <algorithm>
#include <cmath>

namespace usar::progress {

std::string clock_text(double s) {
  const long t = std::lround(std::max(0.0, s));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

std::optional<double> seconds_left(int done, int total, double elapsed_s) {
  if (done <= 0) return std::nullopt;
  return elapsed_s / done * std::max(0, total - done);
}

std::string eta_text(std::optional<double> left_s) { return left_s ? "ETA " + clock_text(*left_s) : "ETA ?"; }

void Printer::show(const std::string& line, double t_s, bool force) {
  if (tty_) {
    std::fprintf(out_, "\r%s\033[K", line.c_str());
    in_place_ = true;
  } else if (force || !last_plain_s_ || t_s - *last_plain_s_ >= every_s_) {
    std::fprintf(out_, "%s\n", line.c_str());
    last_plain_s_ = t_s;
  } else {
    return;
  }
  std::fflush(out_);
}

void Printer::finish() {
  if (!in_place_) return;
  std::fprintf(out_, "\n");
  std::fflush(out_);
  in_place_ = false;
}

}  // namespace usar::progress
