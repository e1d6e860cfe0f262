#include "tests/soak/soak_report.h"

#include <algorithm>
#include <cstdio>
#include <istream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "launcher/core/fleet_display.h"

namespace usar::soak {

namespace {

const std::set<std::string> kKinds{"rss_kib", "deadline_misses", "journal_bytes", "journal_compactions", "map_kib"};

std::string fixed(double v, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

// The mean of `n` values from the start (`from_end` false) or the end of `v`.
double mean(const std::vector<double>& v, std::size_t n, bool from_end) {
  n = std::min(n, v.size());
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum += from_end ? v[v.size() - 1 - i] : v[i];
  return n ? sum / static_cast<double>(n) : 0.0;
}

}  // namespace

std::string to_csv(const Sample& s) {
  return fixed(s.t_s, 1) + "," + s.kind + "," + s.name + "," + std::to_string(s.pid) + "," + std::to_string(s.value) +
         "\n";
}

std::vector<Sample> read_samples(std::istream& in, const std::string& what) {
  std::vector<Sample> out;
  std::string line;
  std::size_t n = 0;
  auto fail = [&](const std::string& why) {
    throw std::runtime_error(what + ":" + std::to_string(n) + ": " + why + " (expected t_s,kind,name,pid,value): '" +
                             line + "'");
  };
  while (std::getline(in, line)) {
    ++n;
    if (n == 1) {
      if (line + "\n" != kCsvHeader) fail("not a soak samples file: the header is wrong");
      continue;
    }
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    if (f.size() != 5) fail(std::to_string(f.size()) + " fields");
    Sample s;
    try {
      std::size_t used = 0;
      s.t_s = std::stod(f[0], &used);
      if (used != f[0].size() || s.t_s < 0) fail("t_s '" + f[0] + "' is not a time >= 0");
      s.pid = std::stol(f[3], &used);
      if (used != f[3].size()) fail("pid '" + f[3] + "' is not a number");
      if (f[4].empty() || f[4][0] == '-') fail("value '" + f[4] + "' is not a count >= 0");
      s.value = std::stoull(f[4], &used);
      if (used != f[4].size()) fail("value '" + f[4] + "' is not a count >= 0");
    } catch (const std::logic_error&) {
      fail("a number does not parse");
    }
    if (!kKinds.count(f[1])) fail("unknown kind '" + f[1] + "' (allowed: rss_kib, deadline_misses, journal_bytes, journal_compactions, map_kib)");
    if (f[2].empty()) fail("empty name");
    s.kind = f[1];
    s.name = f[2];
    out.push_back(std::move(s));
  }
  if (n == 0) throw std::runtime_error(what + ": empty (no header)");
  return out;
}

Report summarise(const std::vector<Sample>& samples, const Limits& limits) {
  Report r;
  r.pass = true;
  struct Series {
    std::vector<std::pair<double, double>> warm;  // (t_s, RSS) from the warm-up on
    std::map<double, double> maps;                // t_s -> the robots' maps
    std::set<long> pids;
    std::uint64_t misses_at_warmup = 0, misses_end = 0;
    bool before_warmup = false;
  };
  std::map<std::string, Series> procs;
  std::map<std::string, JournalRow> journals;
  bool first = true;
  for (const auto& s : samples) {
    r.first_s = first ? s.t_s : std::min(r.first_s, s.t_s);
    r.last_s = std::max(r.last_s, s.t_s);
    first = false;
    if (s.kind == "rss_kib") {
      Series& p = procs[s.name];
      p.pids.insert(s.pid);
      if (s.t_s < limits.warmup_s)
        p.before_warmup = true;
      else
        p.warm.push_back({s.t_s, static_cast<double>(s.value)});
    } else if (s.kind == "map_kib") {
      procs[s.name].maps[s.t_s] = static_cast<double>(s.value);
    } else if (s.kind == "deadline_misses") {
      Series& p = procs[s.name];
      if (s.t_s <= limits.warmup_s) p.misses_at_warmup = s.value;
      p.misses_end = s.value;
    } else {
      JournalRow& j = journals[s.name];
      j.name = s.name;
      if (s.kind == "journal_bytes") {
        j.max_bytes = std::max(j.max_bytes, s.value);
        j.end_bytes = s.value;
      } else {
        // A compaction seen at this sample: the size just sampled (at the same time) is what it kept, or a little more.
        if (s.value > j.compactions) {
          if (j.kept_first == 0) j.kept_first = j.end_bytes;
          j.kept_last = j.end_bytes;
          j.kept_max = std::max(j.kept_max, j.end_bytes);
        }
        j.compactions = s.value;
      }
    }
  }
  for (auto& [name, p] : procs) {
    ProcessRow row;
    row.name = name;
    row.incarnations = static_cast<int>(p.pids.size());
    row.misses = p.misses_end >= p.misses_at_warmup ? p.misses_end - p.misses_at_warmup : p.misses_end;
    const std::size_t w = static_cast<std::size_t>(std::max(1, limits.window));
    if (!p.before_warmup || p.warm.size() < w) {
      row.why = !p.before_warmup ? "first sampled after the warm-up (started late or restarted)"
                                 : "fewer than " + std::to_string(w) + " samples after the warm-up";
    } else {
      std::vector<double> rss, maps;
      for (const auto& [t, v] : p.warm) {
        rss.push_back(v);
        auto m = p.maps.find(t);
        maps.push_back(m == p.maps.end() ? 0.0 : m->second);
      }
      row.has_maps = !p.maps.empty();
      row.rss_warm_kib = mean(rss, w, false);
      row.rss_end_kib = mean(rss, w, true);
      row.map_warm_kib = mean(maps, w, false);
      row.map_end_kib = mean(maps, w, true);
      const double net_warm = row.rss_warm_kib - row.map_warm_kib, net_end = row.rss_end_kib - row.map_end_kib;
      row.growth_pct = net_warm > 0 ? 100.0 * (net_end - net_warm) / net_warm : 0.0;
      if (row.growth_pct > limits.max_growth_pct)
        row.why = std::string(row.has_maps ? "RSS net of its robots' maps" : "RSS") + " grew " + fixed(row.growth_pct, 1) +
                  " % (allowed: <= " + fixed(limits.max_growth_pct, 1) + " %)";
    }
    if (row.misses > limits.max_misses)
      row.why += (row.why.empty() ? "" : "; ") + std::to_string(row.misses) + " deadline misses after the warm-up (allowed: " +
                 std::to_string(limits.max_misses) + ")";
    if (row.incarnations > 1)
      row.why += (row.why.empty() ? "" : "; ") + std::string("restarted (") + std::to_string(row.incarnations) + " pids)";
    row.pass = row.why.empty();
    r.pass = r.pass && row.pass;
    r.processes.push_back(row);
  }
  std::sort(r.processes.begin(), r.processes.end(),
            [](const ProcessRow& a, const ProcessRow& b) { return launch::natural_less(a.name, b.name); });
  for (const auto& [name, threshold] : limits.journal_threshold) {
    JournalRow j;
    if (journals.count(name)) j = journals[name];
    j.name = name;
    j.threshold = threshold;
    j.bound = std::max(threshold, 2 * j.kept_max) + limits.journal_slack_bytes;
    if (!journals.count(name))
      j.why = "never sampled";
    else if (j.max_bytes > j.bound)
      j.why = "held " + std::to_string(j.max_bytes) + " bytes (allowed: <= max(" + std::to_string(threshold) + ", 2 x " +
              std::to_string(j.kept_max) + " kept) + " + std::to_string(limits.journal_slack_bytes) + ")";
    else if (j.compactions == 0)
      j.why = "never compacted (it did not reach its threshold: not shown to be bounded)";
    j.pass = j.why.empty();
    r.pass = r.pass && j.pass;
    r.journals.push_back(j);
  }
  if (r.processes.empty()) r.pass = false;
  return r;
}

std::string format(const Report& r, const Limits& limits) {
  std::ostringstream o;
  o << "| process | pids | RSS at warm-up (MiB) | RSS at end (MiB) | of which maps, warm-up / end (MiB) | growth "
       "(net of maps) | deadline misses | verdict |\n"
    << "|---|---|---|---|---|---|---|---|\n";
  int failed = 0;
  for (const auto& p : r.processes) {
    o << "| " << p.name << " | " << p.incarnations << " | " << fixed(p.rss_warm_kib / 1024.0, 1) << " | "
      << fixed(p.rss_end_kib / 1024.0, 1) << " | "
      << (p.has_maps ? fixed(p.map_warm_kib / 1024.0, 1) + " / " + fixed(p.map_end_kib / 1024.0, 1) : std::string("-"))
      << " | " << (p.growth_pct >= 0 ? "+" : "") << fixed(p.growth_pct, 2) << " % | "
      << p.misses << " | " << (p.pass ? "ok" : "FAIL: " + p.why) << " |\n";
    failed += p.pass ? 0 : 1;
  }
  const auto kib = [](std::uint64_t b) { return fixed(static_cast<double>(b) / 1024.0, 1); };
  o << "\n| journal | max (KiB) | end (KiB) | threshold (KiB) | compactions seen | kept: first, last, max (KiB) | bound (KiB) "
       "| verdict |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& j : r.journals)
    o << "| " << j.name << " | " << kib(j.max_bytes) << " | " << kib(j.end_bytes) << " | " << j.threshold / 1024 << " | "
      << j.compactions << " | " << kib(j.kept_first) << ", " << kib(j.kept_last) << ", " << kib(j.kept_max) << " | "
      << kib(j.bound) << " | " << (j.pass ? "ok" : "FAIL: " + j.why) << " |\n";
  o << "\nRSS: mean of the first " << limits.window << " samples from " << fixed(limits.warmup_s, 0)
    << " s on vs the last " << limits.window << " (" << fixed(r.last_s, 0) << " s); limits: growth <= "
    << fixed(limits.max_growth_pct, 1) << " %, deadline misses <= " << limits.max_misses
    << ", journals compacted and <= max(threshold, 2 x kept) + " << limits.journal_slack_bytes / 1024
    << " KiB; a controller process's (and the bridge's) growth is that of its RSS net of its robots' maps (the bridge: "
       "its merged map and searched area), which grow with what the robots have seen, up to the arena\n";
  o << (r.pass ? "PASS" : "FAIL") << ": " << r.processes.size() - static_cast<std::size_t>(failed) << "/"
    << r.processes.size() << " processes ok, ";
  std::size_t jok = 0;
  for (const auto& j : r.journals) jok += j.pass ? 1 : 0;
  o << jok << "/" << r.journals.size() << " journals ok\n";
  return o.str();
}

}  // namespace usar::soak
