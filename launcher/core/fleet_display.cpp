#include "launcher/core/fleet_display.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>

namespace usar::launch {

namespace {

const char* urgency_name(Urgency u) {
  switch (u) {
    case Urgency::kServiceDown: return "service down";
    case Urgency::kStopped: return "stopped";
    case Urgency::kOffline: return "offline";
    case Urgency::kNeedsAttention: return "need attention";
    case Urgency::kOperatorInControl: return "operator in control";
    case Urgency::kNoStatus: return "no status yet";
    case Urgency::kOk: return "ok";
  }
  return "?";
}

constexpr int kIdWidth = 10;
constexpr int kModeWidth = 22;
constexpr int kAttentionWidth = 16;
constexpr std::size_t kMaxServiceNotes = 3;

std::string fit(std::string line, int width) {
  if (width <= 0) return {};
  return line.size() > static_cast<std::size_t>(width) ? shorten(line, static_cast<std::size_t>(width)) : line;
}

std::string row(const RobotView& r, int width) {
  char buf[256];
  const std::string mode = r.has_status ? shorten(r.mode + "/" + r.behaviour, kModeWidth) : "-";
  const std::string speed = r.has_status ? [&] {
    char s[16];
    std::snprintf(s, sizeof s, "%5.2f", r.speed_mps);
    return std::string(s);
  }() : std::string("    -");
  std::snprintf(buf, sizeof buf, "%-*s %-*s %s  %-*s ", kIdWidth, shorten(r.id, kIdWidth).c_str(), kModeWidth,
                mode.c_str(), speed.c_str(), kAttentionWidth, shorten(r.attention, kAttentionWidth).c_str());
  std::string line = buf;
  const int left = width - static_cast<int>(line.size());
  // "robot_1 has spotted ..." on robot_1's row: the id is already in the first column.
  std::string_view alert = r.alert;
  if (alert.size() > r.id.size() && alert.substr(0, r.id.size()) == r.id && alert[r.id.size()] == ' ')
    alert.remove_prefix(r.id.size() + 1);
  if (left > 0 && !alert.empty()) line += shorten(alert, static_cast<std::size_t>(left));
  while (!line.empty() && line.back() == ' ') line.pop_back();
  return fit(std::move(line), width);
}

}  // namespace

std::string shorten(std::string_view text, std::size_t max) {
  if (text.size() <= max) return std::string(text);
  if (max <= 3) return std::string(text.substr(0, max));
  return std::string(text.substr(0, max - 3)) + "...";
}

bool natural_less(std::string_view a, std::string_view b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i])) != 0;
    const bool db = std::isdigit(static_cast<unsigned char>(b[j])) != 0;
    if (da && db) {
      std::size_t ei = i, ej = j;
      while (ei < a.size() && std::isdigit(static_cast<unsigned char>(a[ei]))) ++ei;
      while (ej < b.size() && std::isdigit(static_cast<unsigned char>(b[ej]))) ++ej;
      std::string_view na = a.substr(i, ei - i), nb = b.substr(j, ej - j);
      while (na.size() > 1 && na.front() == '0') na.remove_prefix(1);
      while (nb.size() > 1 && nb.front() == '0') nb.remove_prefix(1);
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = ei;
      j = ej;
      continue;
    }
    if (a[i] != b[j]) return a[i] < b[j];
    ++i;
    ++j;
  }
  return a.size() - i < b.size() - j;
}

std::string state_counts(const std::vector<RobotView>& robots) {
  std::array<int, static_cast<std::size_t>(Urgency::kOk) + 1> n{};
  for (const auto& r : robots) ++n[static_cast<std::size_t>(r.urgency)];
  std::string out;
  for (std::size_t u = 0; u < n.size(); ++u) {
    if (n[u] == 0) continue;
    if (!out.empty()) out += ", ";
    out += std::to_string(n[u]) + " " + urgency_name(static_cast<Urgency>(u));
  }
  return out.empty() ? "none yet" : out;
}

std::vector<std::string> render_table(const FleetView& view, int width, int height) {
  std::vector<std::string> header;
  header.push_back(view.title);
  if (!view.console_url.empty()) header.push_back("operator console: " + view.console_url);
  header.push_back(view.clock + "  |  " + std::to_string(view.robots.size()) + " robots: " + state_counts(view.robots));
  for (std::size_t i = 0; i < view.services.size() && i < kMaxServiceNotes; ++i) header.push_back(view.services[i]);
  if (view.services.size() > kMaxServiceNotes)
    header.push_back("+" + std::to_string(view.services.size() - kMaxServiceNotes) + " more services not running");
  char heads[128];
  std::snprintf(heads, sizeof heads, "%-*s %-*s %s  %-*s %s", kIdWidth, "ROBOT", kModeWidth, "MODE/BEHAVIOUR", "  M/S",
                kAttentionWidth, "ATTENTION", "NEWEST ALERT");
  header.emplace_back(heads);

  std::vector<std::string> out;
  for (auto& h : header) {
    if (static_cast<int>(out.size()) >= height) return out;
    out.push_back(fit(std::move(h), width));
  }
  std::vector<const RobotView*> sorted;
  for (const auto& r : view.robots) sorted.push_back(&r);
  std::sort(sorted.begin(), sorted.end(), [](const RobotView* a, const RobotView* b) {
    if (a->urgency != b->urgency) return a->urgency < b->urgency;
    return natural_less(a->id, b->id);
  });
  const int room = height - static_cast<int>(out.size());
  if (room <= 0) return out;
  const bool all_fit = static_cast<int>(sorted.size()) <= room;
  const std::size_t shown = all_fit ? sorted.size() : static_cast<std::size_t>(room - 1);
  for (std::size_t i = 0; i < shown; ++i) out.push_back(row(*sorted[i], width));
  if (!all_fit) {
    std::vector<RobotView> rest;
    for (std::size_t i = shown; i < sorted.size(); ++i) rest.push_back(*sorted[i]);
    out.push_back(fit("+" + std::to_string(rest.size()) + " more: " + state_counts(rest), width));
  }
  return out;
}

std::string summary_line(const FleetView& view) {
  std::string line = "summary     | " + view.clock + " | " + std::to_string(view.robots.size()) +
                     " robots: " + state_counts(view.robots);
  for (const auto& s : view.services) line += " | " + s;
  return line;
}

DisplayMode display_mode(bool verbose, bool stdout_is_tty, const char* term) {
  if (verbose) return DisplayMode::kVerbose;
  if (stdout_is_tty && term != nullptr && *term != '\0' && std::string_view(term) != "dumb") return DisplayMode::kTable;
  return DisplayMode::kSummary;
}

bool show_on_tty(std::string_view line) {
  // common/core/log.cpp writes "DEBUG ", "INFO  ", "WARN  ", "ERROR " then "component: message".
  const auto starts = [&](std::string_view p) { return line.substr(0, p.size()) == p; };
  if (starts("DEBUG ") || starts("INFO  ")) return false;
  return true;
}

}  // namespace usar::launch
