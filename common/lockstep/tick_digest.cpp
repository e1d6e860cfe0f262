#include "common/lockstep/tick_digest.h"

#include <algorithm>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "common/core/params.h"

namespace usar::lockstep {

DigestLog::DigestLog(const std::string& file, std::string process) { open(file, std::move(process)); }

void DigestLog::open(const std::string& file, std::string process) {
  if (file_) std::fclose(file_);
  process_ = std::move(process);
  file_ = std::fopen(file.c_str(), "w");
  if (!file_) throw std::runtime_error("could not open the lockstep digest log '" + file + "'");
}

DigestLog::~DigestLog() {
  if (file_) std::fclose(file_);
}

void DigestLog::record(Tick tick, std::string_view input, std::uint64_t digest, std::string_view detail) {
  if (!file_) return;
  std::string in(input), d(detail);
  std::replace(in.begin(), in.end(), ' ', '_');
  std::replace(d.begin(), d.end(), '\n', ' ');
  std::fprintf(file_, "%llu %s %s %016llx%s%s\n", static_cast<unsigned long long>(tick), process_.c_str(), in.c_str(),
               static_cast<unsigned long long>(digest), d.empty() ? "" : " ", d.c_str());
}

void DigestLog::flush() {
  if (file_) std::fflush(file_);
}

std::vector<DigestLine> read_digest_lines(std::istream& in) {
  std::vector<DigestLine> out;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    DigestLine l;
    unsigned long long tick = 0;
    std::string hex;
    if (!(s >> tick >> l.process >> l.input >> hex)) continue;
    try {
      std::size_t used = 0;
      l.digest = std::stoull(hex, &used, 16);
      if (used != hex.size()) continue;
    } catch (const std::exception&) {
      continue;
    }
    l.tick = static_cast<Tick>(tick);
    std::getline(s >> std::ws, l.detail);
    out.push_back(std::move(l));
  }
  return out;
}

namespace {

using Key = std::tuple<Tick, std::string, std::string>;  // tick, process, input

struct Entry {
  std::multiset<std::uint64_t> digests;
  std::string detail;  ///< the details, in the order they were logged
};

std::map<Key, Entry> by_key(const std::vector<DigestLine>& lines, std::map<std::string, Tick>& last) {
  std::map<Key, Entry> out;
  for (const auto& l : lines) {
    Entry& e = out[Key{l.tick, l.process, l.input}];
    e.digests.insert(l.digest);
    if (!l.detail.empty()) e.detail += (e.detail.empty() ? "" : " / ") + l.detail;
    Tick& t = last[l.process];
    t = std::max(t, l.tick);
  }
  return out;
}

std::string shown(const Entry* e) {
  if (!e) return "(none)";
  if (!e->detail.empty()) return e->detail;
  std::string s;
  char buf[24];
  for (std::uint64_t d : e->digests) {
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(d));
    s += (s.empty() ? "" : ",") + std::string(buf);
  }
  return s;
}

}  // namespace

std::optional<Divergence> first_divergence(const std::vector<DigestLine>& a, const std::vector<DigestLine>& b) {
  std::map<std::string, Tick> last_a, last_b;
  const auto ka = by_key(a, last_a);
  const auto kb = by_key(b, last_b);
  // Up to which tick a process's records are comparable: both runs logged it that far.
  auto comparable = [&](const Key& k) {
    const auto ia = last_a.find(std::get<1>(k));
    const auto ib = last_b.find(std::get<1>(k));
    return ia != last_a.end() && ib != last_b.end() && std::get<0>(k) <= std::min(ia->second, ib->second);
  };
  std::optional<Divergence> first;
  auto consider = [&](const Key& k, const Entry* ea, const Entry* eb) {
    if (ea && eb && ea->digests == eb->digests) return;
    if (!comparable(k)) return;
    if (first && std::get<0>(k) > first->tick) return;
    if (first && std::get<0>(k) == first->tick) {
      ++first->others_at_tick;
      return;
    }
    first = Divergence{std::get<0>(k), std::get<1>(k), std::get<2>(k), shown(ea), shown(eb), 0};
  };
  // Keys in tick order: the first found at a tick is the one described.
  auto ia = ka.begin();
  auto ib = kb.begin();
  while (ia != ka.end() || ib != kb.end()) {
    if (ib == kb.end() || (ia != ka.end() && ia->first < ib->first)) {
      consider(ia->first, &ia->second, nullptr);
      ++ia;
    } else if (ia == ka.end() || ib->first < ia->first) {
      consider(ib->first, nullptr, &ib->second);
      ++ib;
    } else {
      consider(ia->first, &ia->second, &ib->second);
      ++ia;
      ++ib;
    }
    const Tick next = std::min(ia != ka.end() ? std::get<0>(ia->first) : ~Tick{0},
                               ib != kb.end() ? std::get<0>(ib->first) : ~Tick{0});
    if (first && next > first->tick) break;
  }
  return first;
}

std::string describe(const Divergence& d, double tick_s) {
  std::string s = "first difference at tick " + std::to_string(d.tick) + " (" +
                  format_number(static_cast<double>(d.tick) * tick_s) + " s): " + d.process + " " + d.input +
                  " (A: " + d.a_detail + " | B: " + d.b_detail + ")";
  if (d.others_at_tick > 0) s += "; " + std::to_string(d.others_at_tick) + " more input(s) differ at that tick";
  return s;
}

}  // namespace usar::lockstep
