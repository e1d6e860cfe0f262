#include "launcher/live_display.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <utility>

namespace usar::launch {

namespace {

constexpr std::size_t kKeptLines = 200;

void terminal_size(int& width, int& height) {
  winsize ws{};
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0 && ws.ws_row > 0) {
    width = ws.ws_col;
    height = ws.ws_row;
  } else {
    width = 80;
    height = 24;
  }
}

}  // namespace

LiveDisplay::LiveDisplay(DisplayMode mode, std::string title, std::string console_url, const StatusMonitor* monitor,
                         double status_period_s)
    : mode_(mode),
      title_(std::move(title)),
      console_url_(std::move(console_url)),
      monitor_(monitor),
      // A terminal with no monitor (--quiet) still redraws the title and the WARN+ lines, at most once a second.
      period_s_(mode == DisplayMode::kSummary ? kSummaryPeriodS
                : mode == DisplayMode::kTable ? std::max(1.0, status_period_s)
                                              : status_period_s),
      next_s_(mode == DisplayMode::kTable ? 0.0 : period_s_) {}

void LiveDisplay::on_child_line(const std::string& name, std::string_view line) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (mode_ != DisplayMode::kTable || (finished_ && show_on_tty(line))) {
    std::printf("%-12s| %.*s\n", name.c_str(), static_cast<int>(line.size()), line.data());
    std::fflush(stdout);
    return;
  }
  if (!show_on_tty(line)) return;
  char prefix[32];
  std::snprintf(prefix, sizeof prefix, "%-12s| ", name.c_str());
  kept_.push_back(prefix + std::string(line));
  if (kept_.size() > kKeptLines) kept_.pop_front();
}

void LiveDisplay::tick(double now_s) {
  if (finished_ || now_s < next_s_) return;
  next_s_ = now_s + period_s_;
  if (mode_ == DisplayMode::kTable) {
    draw_table();
    return;
  }
  if (!monitor_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (mode_ == DisplayMode::kSummary) {
    std::printf("%s\n", summary_line(monitor_->view()).c_str());
  } else {
    for (const auto& line : monitor_->lines()) std::printf("%-12s| %s\n", "status", line.c_str());
  }
  std::fflush(stdout);
}

void LiveDisplay::finish() {
  if (mode_ == DisplayMode::kTable && !finished_) draw_table();
  std::lock_guard<std::mutex> lock(mutex_);
  finished_ = true;
  monitor_ = nullptr;
}

void LiveDisplay::draw_table() {
  int width = 0, height = 0;
  terminal_size(width, height);
  std::lock_guard<std::mutex> lock(mutex_);
  // Every line but the last of the screen: a newline after the last would scroll the header off.
  const int usable = std::max(1, height - 1);
  const int log_rows = std::min(static_cast<int>(kept_.size()), usable / 4);
  std::vector<std::string> frame;
  if (monitor_) {
    FleetView v = monitor_->view();
    v.title = title_;
    v.console_url = console_url_;
    frame = render_table(v, width, usable - log_rows);
  } else {
    frame.push_back(shorten(title_, static_cast<std::size_t>(width)));
    if (!console_url_.empty())
      frame.push_back(shorten("operator console: " + console_url_, static_cast<std::size_t>(width)));
  }
  const std::size_t room = static_cast<std::size_t>(std::max(0, usable - static_cast<int>(frame.size())));
  const std::size_t n = std::min(room, kept_.size());
  for (std::size_t i = kept_.size() - n; i < kept_.size(); ++i)
    frame.push_back(shorten(kept_[i], static_cast<std::size_t>(width)));
  std::string out = "\033[H";
  for (const auto& line : frame) out += line + "\033[K\n";
  out += "\033[J";
  std::fputs(out.c_str(), stdout);
  std::fflush(stdout);
}

}  // namespace usar::launch
